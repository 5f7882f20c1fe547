#pragma once

// Test fixtures: demo data, bad image files, small helpers. Never used by the product.

#include "demo/demogenerator.h"
#include "jobs/job.h"
#include "project/projectstore.h"

#include <QMap>
#include <QString>

#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace markerlabel::test {

// A small demo set (fast to render) or the full one, rendered into `dir`.
QList<DemoFrame> makeDemo(const QString &dir, bool full = false, quint64 seed = 1);

QString realDataDir();
// ../shared/rosbags beside the clone: bags written by the ROS ecosystem's libraries, with
// ground_truth.json. Empty if it is not there.
QString rosbagsDir();
// In a test's initTestCase: skips without ../shared/rosbags, fails without it on CI.
#define MARKERLABEL_REQUIRE_ROSBAGS()                                                              \
    do {                                                                                           \
        if (markerlabel::test::rosbagsDir().isEmpty()) {                                           \
            if (qEnvironmentVariableIsSet("CI"))                                                   \
                QFAIL("../shared/rosbags is missing");                                             \
            QSKIP("../shared/rosbags is not beside this clone");                                   \
        }                                                                                          \
    } while (false)
void writeBytes(const QString &path, const QByteArray &bytes);
// Every file below `dir` (hidden ones too), relative to it, sorted.
QStringList filesUnder(const QString &dir);
// Every entry below `dir` (links not followed), relative to it -> its SHA-1, "link:TARGET" or
// "dir".
QMap<QString, QByteArray> snapshot(const QString &dir);
QByteArray fileHash(const QString &path);
// Overwrites the root page of `table` in the SQLite file `project` (after its 8-byte header) with
// zeroes or with pseudo-random bytes, as a failing disk would. False if the page was not found.
bool damageTablePage(const QString &project, const QString &table, bool zeroes);
QByteArray encode(const cv::Mat &image, const char *extension);
// A JPEG whose EXIF Orientation tag is `orientation` (1..8).
QByteArray jpegWithExifOrientation(const cv::Mat &image, int orientation);
// A valid-looking PNG header claiming width x height, with no pixel data behind it.
QByteArray pngHeaderClaiming(quint32 width, quint32 height);
// A real JPEG or TIFF (".jpg", ".tif"), as OpenCV writes it, whose header is changed to claim
// width x height: a decoder that trusts the header allocates the whole image before it finds the
// data short.
QByteArray imageClaiming(const char *extension, quint16 width, quint16 height);
// Renders DICT_ARUCO_ORIGINAL marker `id`, `side` px, on white, in a (w x h) grey image at (x, y).
cv::Mat imageWithMarker(int id, int side, int x, int y, int w = 640, int h = 480);
// Marker `id` of DICT_ARUCO_ORIGINAL printed on a light plate (a cell of margin), its corners at
// `corners` in OpenCV's order (any may lie outside the image: a marker cut by the border), over
// a background like a camera's: a lighting gradient and sensor noise (fixed seed).
cv::Mat markerInScene(int id, const std::vector<cv::Point2f> &corners,
                      cv::Size size = cv::Size(640, 480));
// Several such markers, each an ID and its corners, in one scene.
cv::Mat markersInScene(const std::vector<std::pair<int, std::vector<cv::Point2f>>> &markers,
                       cv::Size size = cv::Size(640, 480));
// The same over a photograph (grey, resized to `size`) instead of a plain gradient.
cv::Mat markersOnPhoto(const std::vector<std::pair<int, std::vector<cv::Point2f>>> &markers,
                       const QString &photo, cv::Size size = cv::Size(640, 480));
// The same scene with a flat dark square where the marker would be (its own sensor noise, no
// cells): dark on a light plate like a marker, but nothing to read.
cv::Mat flatSquareInScene(const std::vector<cv::Point2f> &corners,
                          cv::Size size = cv::Size(640, 480));
// The largest distance of a corner of `found` to the matching corner of `truth`, over the four
// ways round (`found` may start at any corner).
double cornerError(const std::vector<cv::Point2f> &found, const std::vector<cv::Point2f> &truth);
// The same (`all`), and for that matching the largest distance at the corners of `truth` inside
// `visible` (a marker cut by the image border).
struct CornerErrors {
    double all = 1e9;
    double inside = 1e9;
};
CornerErrors cornerErrors(const std::vector<cv::Point2f> &found,
                          const std::vector<cv::Point2f> &truth, const cv::Rect &visible);
bool runningAsRoot();
// Imports `inputs` into `store` through the real ImportJob (sources, frames, duplicates left
// out), waiting for it. Returns the frames added.
int addImported(ProjectStore &store, const QStringList &inputs);
// Starts `job` and waits (handling events) until it has finished; false on timeout.
bool runToEnd(markerlabel::Job &job, int timeoutMs = 120000);

// A finished detection of `frameId` with one automatic label of `markerId` (640x480, flagged).
FrameDetection detectionWithLabel(qint64 frameId, int markerId);
// A project file at an older schema `version`, with `statements` run on it, as an older
// MarkerLabel left it. False (and a message) if any step fails.
bool writeOldProject(const QString &file, int version, const QStringList &statements,
                     QString *error);

// What Ajv (tests/node) says of a report against docs/formats/report.schema.json: empty when it
// is valid; with `lines`, a JSON Lines report. Fails the calling test on CI when the clients are
// not installed, and says so otherwise.
QString reportSchemaProblems(const QString &report, bool lines = false);

// One run of the built markerlabel-cli: exit code (-1 crashed, -2 timed out and killed), output.
struct CliRun {
    int code = -1;
    QString out;
    QString err;
};
CliRun runCli(const QStringList &args, int timeoutMs = 120000);

// One file of the image corpus every input path is tested with (import, annotate, display, export).
struct CorpusFile {
    QString name;      // relative to the corpus folder
    bool readable;     // false: must be reported by name, and the rest processed
    int markerId;      // marker 131 is in every readable image that has one, else -1
    QString errorPart; // for unreadable ones: what the message must say
};
// Writes the corpus into `dir`: zero-byte, truncated JPEG and PNG, text named .jpg, PNG named .jpg,
// 1x1, a PNG header claiming 30000x30000, 16-bit, CMYK, grey, RGBA, EXIF-rotated, names with
// spaces and non-ASCII, a broken link, a symlink loop, and (unless root) a file without read
// permission. Returns what each file must give.
QList<CorpusFile> writeImageCorpus(const QString &dir);

} // namespace markerlabel::test
