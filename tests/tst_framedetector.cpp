#include "detection/arucoadapter.h"
#include "detection/framedetector.h"
#include "media/blur.h"
#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <functional>

using namespace markerlabel;

Q_DECLARE_METATYPE(std::vector<cv::Point2f>)

namespace {
// Whether `d` has a hint for `reason` whose centre lies on the marker at `corners`: the person
// is shown where to look.
bool hasHintOn(const FrameDetection &d, const QString &reason,
               const std::vector<cv::Point2f> &corners)
{
    for (const ReviewHint &h : d.hints) {
        const QPointF c = (h.corners[0] + h.corners[1] + h.corners[2] + h.corners[3]) / 4;
        if (h.reason == reason &&
            cv::pointPolygonTest(corners, cv::Point2f(float(c.x()), float(c.y())), false) > 0)
            return true;
    }
    return false;
}

std::unique_ptr<FrameDetector> detectorFor(const MarkerSet &markers,
                                           const QString &passes = QStringLiteral("default"))
{
    DetectorConfig config;
    config.markers = markers;
    config.passes = passes;
    QString error;
    auto detector = FrameDetector::create(config, &error);
    if (!detector)
        qFatal("%s", qPrintable(error));
    return detector;
}
} // namespace

class TestFrameDetector : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_demo;

    // Still `still` of the camera set of `seed`, rendered into the test's directory (the first
    // stills of a seed render as in the whole set): false where it could not be rendered.
    bool renderCameraStill(int seed, int still, DemoFrame &frame, QString &file)
    {
        CameraSetOptions options;
        options.seed = quint64(seed);
        options.frames = still;
        options.sequences = 0;
        // (opencv-doc, which scripts/install-deps.sh installs, holds the photographs.)
        options.backgrounds = DemoGenerator::backgroundPhotos(
            QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
        if (options.backgrounds.isEmpty())
            return false;
        const QString dir = m_dir.filePath(QStringLiteral("camera-%1").arg(seed));
        QString error;
        const QList<DemoFrame> frames = DemoGenerator::generateCameraSet(dir, options, &error);
        if (frames.size() < still) {
            qWarning("%s", qPrintable(error));
            return false;
        }
        frame = frames[still - 1];
        file = QDir(dir).filePath(frame.file);
        return true;
    }

    // No pass reads `marker` of `frame` (no label lies on it, and nothing is labelled with an ID
    // the frame does not hold), yet the frame is flagged with `reason` where the marker is.
    void verifyUnreadAndFlaggedThere(const DemoFrame &frame, const QString &file,
                                     const DemoMarker &marker, const QString &reason)
    {
        std::vector<cv::Point2f> corners;
        for (const QPointF &p : marker.corners)
            corners.emplace_back(float(p.x()), float(p.y()));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QSet<int> truth;
        for (const DemoMarker &m : frame.markers)
            truth.insert(m.id);
        for (const Label &l : d.labels) {
            QVERIFY2(truth.contains(l.markerId), qPrintable(QString::number(l.markerId)));
            const QPointF c = l.box.center();
            QVERIFY2(cv::pointPolygonTest(corners, cv::Point2f(float(c.x()), float(c.y())), false) <
                         0,
                     "read after all: not tested");
        }
        QVERIFY2(hasHintOn(d, reason, corners), qPrintable(d.flags.join(u',')));
        QVERIFY(d.flags.contains("needs_review"));
    }

    // The marker `id` of `frame` that `matches` (the first; null if none).
    static const DemoMarker *markerOf(
        const DemoFrame &frame, int id,
        const std::function<bool(const DemoMarker &)> &matches = [](const DemoMarker &) {
            return true;
        })
    {
        for (const DemoMarker &m : frame.markers)
            if (m.id == id && matches(m))
                return &m;
        return nullptr;
    }

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_demo = test::makeDemo(m_dir.filePath("demo"), true);
    }

    void demoHasNoWrongIdsAndFindsSharpMarkers()
    {
        auto detector = detectorFor(*MarkerSet::preset("rcll"));
        QHash<QString, int> truth, found;
        int wrong = 0, ignoredForeign = 0, foreign = 0;
        for (const DemoFrame &frame : m_demo) {
            const FrameDetection d =
                detector->detectFile(1, QDir(m_dir.filePath("demo")).filePath(frame.file));
            QVERIFY2(d.ok, qPrintable(d.error));
            QCOMPARE(QSize(d.width, d.height), QSize(1280, 720));
            for (const DemoMarker &m : frame.markers) {
                if (!m.whitelisted) {
                    ++foreign;
                    continue;
                }
                ++truth[frame.condition];
                for (const Label &l : d.labels)
                    if (l.markerId == m.id && iou(l.box, boundingBox(m.corners)) >= 0.5)
                        ++found[frame.condition];
            }
            for (const Label &l : d.labels) {
                bool matched = false;
                for (const DemoMarker &m : frame.markers)
                    matched |= m.id == l.markerId && iou(l.box, boundingBox(m.corners)) >= 0.5;
                if (!matched)
                    ++wrong;
                QCOMPARE(l.source, LabelSource::Aruco);
                QCOMPARE(l.status, LabelStatus::Auto);
                QCOMPARE(l.pass, QStringLiteral("default"));
            }
            for (const IgnoredMarker &m : d.ignored) {
                QVERIFY(!MarkerSet::preset("rcll")->allows(m.markerId));
                ++ignoredForeign;
            }
            if (frame.condition == QLatin1String("negative")) {
                QVERIFY(d.labels.isEmpty());
                // Flagged only with a reason beyond being empty; then no_marker_found says so too.
                QCOMPARE(d.flags.contains("needs_review"), d.flags.contains("no_marker_found"));
            }
        }
        QCOMPARE(wrong, 0);
        QVERIFY(foreign > 0);
        QVERIFY(ignoredForeign > 0);
        const double sharpRecall = double(found["sharp"]) / truth["sharp"];
        const double motionRecall = double(found["motion"]) / truth["motion"];
        qInfo("plain OpenCV recall on demo: sharp %.2f, motion %.2f, defocus %.2f", sharpRecall,
              motionRecall, double(found["defocus"]) / truth["defocus"]);
        QVERIFY(sharpRecall >= 0.9);
        QVERIFY(motionRecall < sharpRecall); // the demo has frames plain OpenCV cannot read
    }

    // The robust passes find what plain OpenCV finds and, on the blurred frames, at least 15
    // points more of the markers (the target), never a wrong ID. An automatic label from the
    // extra passes was read on two different images; what one image alone gave is a suggestion.
    void robustPassesAddRecallWithoutWrongIds()
    {
        auto plain = detectorFor(*MarkerSet::preset("rcll"), "default");
        auto robust = detectorFor(*MarkerSet::preset("rcll"), "robust");
        int blurred = 0, plainFound = 0, robustFound = 0, sharp = 0, plainSharp = 0,
            robustSharp = 0;
        int wrong = 0, deblurred = 0, suggested = 0;
        // The images behind each pass: a label needs passes from two of them.
        // (soft_*: the cells' means compared with the whitelisted codes on that image.)
        const QHash<QString, int> imageOf{{"soft_full", 0},
                                          {"half", 1},
                                          {"soft_half", 1},
                                          {"deblurred_half", 2},
                                          {"soft_deblurred_half", 2},
                                          {"deblurred_quarter", 3},
                                          {"soft_deblurred_quarter", 3},
                                          {"soft_deblurred_full", 4},
                                          {"refocused_half", 5},
                                          {"soft_refocused_half", 5},
                                          {"soft_refocused_full", 6}};
        for (const DemoFrame &frame : m_demo) {
            const QString file = QDir(m_dir.filePath("demo")).filePath(frame.file);
            const FrameDetection p = plain->detectFile(1, file), r = robust->detectFile(1, file);
            auto found = [&](const FrameDetection &d) {
                int n = 0;
                for (const DemoMarker &m : frame.markers)
                    for (const Label &l : d.labels)
                        n += l.status == LabelStatus::Auto && l.markerId == m.id &&
                             iou(l.box, boundingBox(m.corners)) >= 0.5;
                return n;
            };
            const bool isBlurred = frame.condition == QLatin1String("motion") ||
                                   frame.condition == QLatin1String("defocus");
            int whitelisted = 0;
            for (const DemoMarker &m : frame.markers)
                whitelisted += m.whitelisted;
            (isBlurred ? blurred : sharp) += whitelisted;
            (isBlurred ? plainFound : plainSharp) += found(p);
            (isBlurred ? robustFound : robustSharp) += found(r);
            for (const Label &l : r.labels) {
                bool matched = false;
                for (const DemoMarker &m : frame.markers)
                    matched |= m.id == l.markerId && iou(l.box, boundingBox(m.corners)) >= 0.5;
                wrong += !matched;
                suggested += l.status == LabelStatus::Suggested;
                deblurred += l.status == LabelStatus::Auto && l.pass.contains("deblurred");
                if (l.pass == QLatin1String("default") ||
                    l.pass == QLatin1String("default+checked_small")) {
                    QCOMPARE(l.status, LabelStatus::Auto);
                    continue;
                }
                QSet<int> images;
                for (const QString &pass : l.pass.split(u'+')) {
                    QVERIFY2(imageOf.contains(pass), qPrintable(l.pass));
                    images.insert(imageOf.value(pass));
                }
                QCOMPARE(l.status, images.size() >= 2 ? LabelStatus::Auto : LabelStatus::Suggested);
            }
        }
        const double plainRecall = double(plainFound) / blurred,
                     robustRecall = double(robustFound) / blurred;
        qInfo("blurred frames: plain %d, robust %d of %d (recall %.2f -> %.2f; %d deblurred); "
              "sharp: %d, %d of %d; %d suggestions",
              plainFound, robustFound, blurred, plainRecall, robustRecall, deblurred, plainSharp,
              robustSharp, sharp, suggested);
        QVERIFY(robustRecall >= plainRecall + 0.15);
        QVERIFY(robustSharp >= plainSharp);
        QVERIFY(deblurred > 0);
        QCOMPARE(wrong, 0);
    }

    // Blur alone never puts a frame in the review queue: a blurred frame whose markers were all
    // read is a hard example, marked `blurred`. (Demo frames, robust passes.)
    void aBlurredFrameReadInFullIsAHardExample()
    {
        auto robust = detectorFor(*MarkerSet::preset("rcll"), "robust");
        int complete = 0, queued = 0, markedBlurred = 0;
        for (const DemoFrame &frame : m_demo) {
            if (frame.condition != QLatin1String("motion") &&
                frame.condition != QLatin1String("defocus"))
                continue;
            const FrameDetection d =
                robust->detectFile(1, QDir(m_dir.filePath("demo")).filePath(frame.file));
            bool all = true;
            for (const DemoMarker &m : frame.markers)
                all &= !m.whitelisted ||
                       std::any_of(d.labels.cbegin(), d.labels.cend(), [&](const Label &l) {
                           return l.status == LabelStatus::Auto && l.markerId == m.id &&
                                  iou(l.box, boundingBox(m.corners)) >= 0.5;
                       });
            if (!all || frame.markers.isEmpty())
                continue;
            ++complete;
            queued += d.flags.contains(QLatin1String(flag::NeedsReview));
            markedBlurred += d.flags.contains(QLatin1String(flag::Blurred));
            QVERIFY2(!d.flags.contains(QLatin1String(flag::LowSharpness)), qPrintable(frame.file));
        }
        qInfo("%d blurred frames read in full: %d in the review queue, %d marked blurred", complete,
              queued, markedBlurred);
        QVERIFY(complete >= 10);
        QVERIFY2(queued * 10 <= complete, "at most one in ten (for another reason than blur)");
        QVERIFY2(markedBlurred * 10 >= complete * 9, "nine in ten are marked blurred");
    }

    void anUnreadableBlurredFrameIsQueued_data()
    {
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("queued");
        QTest::newRow("sharp") << 0.0 << 0.0 << 0.0 << false;
        QTest::newRow("motion 30 px at 0°") << 30.0 << 0.0 << 0.0 << true;
        QTest::newRow("motion 24 px at 60°") << 24.0 << 60.0 << 0.0 << true;
        QTest::newRow("defocus 8") << 0.0 << 0.0 << 8.0 << true;
    }

    // A real outdoor photo (its one marker, ID 100, is outside the RCLL set): sharp, nothing of
    // the set is there and the frame is clean; blurred past reading, nothing can be concluded,
    // so it is queued and the reason names the blur.
    void anUnreadableBlurredFrameIsQueued()
    {
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, queued);
        cv::Mat image =
            cv::imread(QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg").toStdString(),
                       cv::IMREAD_COLOR);
        QVERIFY(!image.empty());
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        const QString file = m_dir.filePath("outdoor.png");
        QVERIFY(cv::imwrite(file.toStdString(), image));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY(d.ok);
        QCOMPARE(d.flags.contains(QLatin1String(flag::NeedsReview)), queued);
        QCOMPARE(d.flags.contains(QLatin1String(flag::UnreadableBlur)), queued);
        QCOMPARE(d.flags.contains(QLatin1String(flag::Blurred)), queued);
    }

    // chocclusion_original.jpg: 13 DICT_6X6_250 markers, six of them 18-20 px on their shortest
    // side. Below the smallest side a read is kept when its own code fits the cells clearly, so
    // all 13 are labelled, with their ground-truth corners and no other label.
    void smallMarkersOnARealPhotoAreKept()
    {
        QFile file(QDir(test::realDataDir()).filePath("ground_truth.json"));
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonArray markers = QJsonDocument::fromJson(file.readAll())
                                       .object()
                                       .value("chocclusion_original.jpg")
                                       .toObject()
                                       .value("markers")
                                       .toArray();
        QCOMPARE(markers.size(), 13);
        for (const QString &passes : {QStringLiteral("default"), QStringLiteral("robust")}) {
            const FrameDetection d =
                detectorFor(MarkerSet::fromIds("DICT_6X6_250", allMarkerIds("DICT_6X6_250")),
                            passes)
                    ->detectFile(1, QDir(test::realDataDir()).filePath("chocclusion_original.jpg"));
            QCOMPARE(d.labels.size(), markers.size());
            int small = 0;
            for (const QJsonValue &v : markers) {
                const int id = v.toObject().value("id").toInt();
                const auto it = std::find_if(d.labels.cbegin(), d.labels.cend(),
                                             [&](const Label &l) { return l.markerId == id; });
                QVERIFY2(it != d.labels.cend(), qPrintable(QString::number(id)));
                QCOMPARE(it->status, LabelStatus::Auto);
                small += it->pass.contains("checked_small");
            }
            QVERIFY(small >= 5);
            QVERIFY(!d.flags.contains(QLatin1String(flag::SmallMarker)));
        }
    }

    // Below the smallest side (20 px) a read is kept when the code fits the cells clearly: a
    // clean 14 px marker is labelled; under 10 px (7 cells of under 1.5 px) nothing is.
    void smallReadsNeedTheirCodeToFit_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<int>("labels");
        QTest::newRow("14 px") << 14 << 1;
        QTest::newRow("21 px, above the smallest side") << 21 << 1;
    }
    void smallReadsNeedTheirCodeToFit()
    {
        QFETCH(int, side);
        QFETCH(int, labels);
        const cv::Mat pattern =
            aruco::renderMarker(*aruco::dictionaryId("DICT_ARUCO_ORIGINAL"), 101, 7);
        cv::Mat image(120, 160, CV_8U, cv::Scalar(220)), big;
        cv::resize(pattern, big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
        big.copyTo(image(cv::Rect(70, 50, side, side)));
        const QString file = m_dir.filePath("small.png");
        QVERIFY(cv::imwrite(file.toStdString(), image));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QCOMPARE(int(d.labels.size()), labels);
        QCOMPARE(d.labels.first().markerId, 101);
        QCOMPARE(d.labels.first().pass.contains("checked_small"), side < 20);
    }

    // Markers of the same dictionary outside the whitelist, motion-blurred: whatever pass reads
    // them (OpenCV's, or soft decoding against every code of the dictionary, see
    // tst_codescorer), no whitelisted ID is made up; a whitelisted marker under the same blur is
    // read.
    void blurredForeignMarkersAreNotReadAsWhitelisted_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<bool>("whitelisted");
        for (int id : {7, 300, 555, 1000})
            QTest::addRow("foreign %d", id) << id << false;
        QTest::newRow("RCLL 113") << 113 << true;
    }
    void blurredForeignMarkersAreNotReadAsWhitelisted()
    {
        QFETCH(int, id);
        QFETCH(bool, whitelisted);
        int labelled = 0, right = 0;
        for (double angle : {0.0, 35.0, 80.0, 125.0}) {
            cv::Mat image = test::imageWithMarker(id, 110, 260, 150);
            blur::motion(image, 13, angle);
            const QString file =
                m_dir.filePath(QStringLiteral("foreign-%1-%2.png").arg(id).arg(angle));
            QVERIFY(cv::imwrite(file.toStdString(), image));
            const FrameDetection d =
                detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
            for (const Label &l : d.labels) {
                ++labelled;
                right += l.markerId == id;
            }
        }
        if (whitelisted)
            QVERIFY(right >= 3);
        else
            QCOMPARE(labelled, 0);
    }

    void realPhotoCornersMatchGroundTruth()
    {
        QFile file(QDir(test::realDataDir()).filePath("ground_truth.json"));
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject truth = QJsonDocument::fromJson(file.readAll())
                                      .object()
                                      .value("singlemarkersoriginal.jpg")
                                      .toObject();
        auto detector =
            detectorFor(MarkerSet::fromIds("DICT_6X6_250", allMarkerIds("DICT_6X6_250")));
        const FrameDetection d = detector->detectFile(
            1, QDir(test::realDataDir()).filePath("singlemarkersoriginal.jpg"));
        QVERIFY(d.ok);
        const QJsonArray markers = truth.value("markers").toArray();
        QCOMPARE(d.labels.size(), markers.size());
        for (const QJsonValue &v : markers) {
            const int id = v.toObject().value("id").toInt();
            const auto it = std::find_if(d.labels.cbegin(), d.labels.cend(),
                                         [&](const Label &l) { return l.markerId == id; });
            QVERIFY2(it != d.labels.cend(), qPrintable(QString::number(id)));
            const QJsonArray corners = v.toObject().value("corners").toArray();
            for (int i = 0; i < 4; ++i) {
                const QPointF expected(corners[i].toArray()[0].toDouble(),
                                       corners[i].toArray()[1].toDouble());
                QVERIFY((it->corners[i] - expected).manhattanLength() < 4);
            }
        }
    }

    void whitelistDecidesLabelOrIgnored_data()
    {
        QTest::addColumn<QString>("ids");
        QTest::addColumn<int>("labels");
        QTest::addColumn<int>("ignored");
        QTest::newRow("whitelisted") << "100" << 1 << 0;
        QTest::newRow("whole dictionary") << "0-1023" << 1 << 0;
        QTest::newRow("not whitelisted") << "1,2,3" << 0 << 1;
    }
    void whitelistDecidesLabelOrIgnored()
    {
        QFETCH(QString, ids);
        QFETCH(int, labels);
        QFETCH(int, ignored);
        auto detector =
            detectorFor(MarkerSet::fromIds("DICT_ARUCO_ORIGINAL", *MarkerSet::parseIdList(ids)));
        const FrameDetection d =
            detector->detectFile(7, QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg"));
        QVERIFY(d.ok);
        QCOMPARE(d.labels.size(), labels);
        QCOMPARE(d.ignored.size(), ignored);
        if (labels) {
            QCOMPARE(d.labels[0].markerId, 100);
            QCOMPARE(d.labels[0].frameId, 7);
            QVERIFY(d.labels[0].box.width() > 80);
        } else {
            QCOMPARE(d.ignored[0].markerId, 100);
            QVERIFY(d.flags.contains("ignored_marker"));
        }
    }

    void smallMarkersAndBorders_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<int>("x");
        QTest::addColumn<int>("labels");
        QTest::addColumn<bool>("atBorder");
        QTest::newRow("large") << 120 << 200 << 1 << false;
        QTest::newRow("below the smallest side, its code clear") << 14 << 200 << 1 << false;
        // 18 px: cells of 2.6 px blend with their neighbours, so the code does not fit clearly.
        QTest::newRow("below the smallest side, its code unclear") << 18 << 200 << 0 << false;
        QTest::newRow("touching the edge") << 120 << 1 << 1 << true;
    }
    void smallMarkersAndBorders()
    {
        QFETCH(int, side);
        QFETCH(int, x);
        QFETCH(int, labels);
        QFETCH(bool, atBorder);
        const QString file = m_dir.filePath(QStringLiteral("synthetic-%1-%2.png").arg(side).arg(x));
        test::writeBytes(file, test::encode(test::imageWithMarker(101, side, x, 150), ".png"));
        auto detector = detectorFor(*MarkerSet::preset("rcll"));
        const FrameDetection d = detector->detectFile(1, file);
        QVERIFY(d.ok);
        QCOMPARE(d.labels.size(), labels);
        QCOMPARE(d.flags.contains("marker_at_border"), atBorder);
        QCOMPARE(d.flags.contains("needs_review"), labels == 0 || atBorder);
        QCOMPARE(d.flags.contains("small_marker"), labels == 0); // read, but too small to label
        QCOMPARE(d.hints.size(), labels == 0 ? 1 : 0);           // and where it is
        if (labels == 0) {
            QCOMPARE(d.hints.first().reason, QStringLiteral("small_marker"));
            QVERIFY(boundingBox(d.hints.first().corners).intersects(QRectF(x, 150, side, side)));
        }
        QVERIFY(d.sharpness > 0);
        QCOMPARE(d.signature.size(), 32 * 18);
    }

    // Markers OpenCV cannot see at all: one with a corner covered (its outline has five sides)
    // and two cut by the border. The first is labelled (a soft read of its completed square, on
    // two images automatic, on one a suggestion) or at least flagged; the cut ones flag their
    // frame. None gives a wrong label.
    void markersOpenCvDropsAreFoundOrFlagged_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::addColumn<bool>("covered");
        QTest::addColumn<double>("motion"); // px, at 30 degrees
        QTest::addColumn<QString>("flag");
        QTest::newRow("a corner covered")
            << std::vector<cv::Point2f>{{250, 170}, {362, 178}, {355, 290}, {246, 284}} << true
            << 0.0 << QString();
        QTest::newRow("cut by the border, turned away")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}} << false
            << 0.0 << QStringLiteral("marker_cut");
        // Streaked: its square and cells show only on the restored image.
        QTest::newRow("cut by the border, turned away, motion-blurred")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}} << false
            << 18.0 << QStringLiteral("marker_cut");
        // In the top right corner, every cell of the code inside the image, the black frame past
        // both borders, slightly blurred (camera-set seed 4, CAM_0088, at half the frame's width):
        // a square with some cells outside fits no code there, the whole code reads clearly.
        QTest::newRow("only its black frame cut by two borders")
            << std::vector<cv::Point2f>{{568, 14}, {662, -2}, {671, 105}, {575, 103}} << false
            << 4.0 << QStringLiteral("marker_cut");
        // In the bottom-left corner, only one corner inside; one side ends just past the left
        // border, the other runs far past the bottom (camera-set seed 602, CAM_0004).
        QTest::newRow("a corner inside, one side far past the border")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << false << 0.0
            << QStringLiteral("marker_cut");
        // Two corners cut off by the left border, the third on it (seed 601, CAM_0005, twice
        // the size): the visible outline is a triangle.
        QTest::newRow("two corners cut off by one border")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << false << 0.0
            << QStringLiteral("marker_cut");
    }
    void markersOpenCvDropsAreFoundOrFlagged()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        QFETCH(bool, covered);
        QFETCH(double, motion);
        QFETCH(QString, flag);
        cv::Mat image = test::markerInScene(113, corners);
        if (motion > 0)
            blur::motion(image, motion, 30);
        if (covered) { // a light wedge over the top-left corner
            const cv::Point2f a = corners[0], centre = (corners[0] + corners[2]) * 0.5f;
            const std::vector<cv::Point> wedge{
                cv::Point(a + (a - centre) * 0.3f), cv::Point(a + (corners[1] - a) * 0.45f),
                cv::Point(a + (centre - a) * 0.4f), cv::Point(a + (corners[3] - a) * 0.45f)};
            cv::fillConvexPoly(image, wedge, cv::Scalar(190), cv::LINE_AA);
        }
        const QString file =
            m_dir.filePath(QStringLiteral("dropped-%1.png")
                               .arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection plain =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QVERIFY2(plain.labels.isEmpty(), "OpenCV reads the marker: the case is not tested");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        for (const Label &l : d.labels)
            QCOMPARE(l.markerId, 113);
        // Every reason with a place marks it, on the marker: the person sees where to look.
        const auto hintOnMarker = [&](const QString &reason) {
            return hasHintOn(d, reason, corners);
        };
        if (covered) {
            QVERIFY2(!d.labels.isEmpty() || d.flags.contains("rejected_candidates"),
                     qPrintable(d.flags.join(u',')));
            QCOMPARE(d.flags.contains("needs_review"),
                     d.labels.isEmpty() || d.labels.first().status != LabelStatus::Auto);
            QCOMPARE(hintOnMarker("rejected_candidates"), d.flags.contains("rejected_candidates"));
        } else {
            QVERIFY2(d.flags.contains(flag), qPrintable(d.flags.join(u',')));
            QVERIFY(d.flags.contains("needs_review"));
            QVERIFY(hintOnMarker(flag));
        }
        for (const ReviewHint &h : d.hints)
            QVERIFY2(d.flags.contains(h.reason), qPrintable(h.reason)); // no hint without its flag
    }

    // A small marker a fifth past the left border, over a photograph (as on camera-set seed 9,
    // CAM_0001): the fit to its visible edges can put the hidden side on a cell edge inside,
    // where the visible cells read as no code; the square guessed a few depths across the cut
    // reads, and flags the frame.
    void aCutMarkerFlagsItsFrameWhereverTheFitPutsItsHiddenSide_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<QString>("photo"); // empty: the plain scene
        const std::vector<cv::Point2f> corners{
            {-11.12f, 222.13f}, {30.47f, 216.28f}, {36.32f, 257.87f}, {-5.27f, 263.72f}};
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::newRow("121 over a building")
            << 121 << QStringLiteral("/usr/share/doc/opencv-doc/examples/data/building.jpg")
            << corners;
        QTest::newRow("113 in the plain scene") << 113 << QString() << corners;
    }
    void aCutMarkerFlagsItsFrameWhereverTheFitPutsItsHiddenSide()
    {
        QFETCH(int, id);
        QFETCH(QString, photo);
        QFETCH(std::vector<cv::Point2f>, corners);
        // (opencv-doc, which scripts/install-deps.sh installs, holds the photograph.)
        const cv::Mat image = photo.isEmpty() ? test::markerInScene(id, corners)
                                              : test::markersOnPhoto({{id, corners}}, photo);
        QVERIFY2(!image.empty(), qPrintable(photo));
        const QString file = m_dir.filePath(QStringLiteral("cut-%1.png").arg(id));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY2(d.flags.contains("marker_cut"), qPrintable(d.flags.join(u',')));
        QVERIFY(hasHintOn(d, "marker_cut", corners));
        QVERIFY(d.labels.isEmpty());
    }

    // A marker with a corner covered (a cable, a gripper) in a colour of the scene, beside one
    // OpenCV reads. A mid-grey cover leaves enough cells to read it. A light cover reaching far
    // in defeats decoding of the whole square, but the cells outside the corner read as a
    // whitelisted code and flag the frame where the marker is (`marker_covered`, unless another
    // reason already points there). A foreign marker or a printed dark square with a corner
    // covered flags nothing.
    void aCoveredMarkerIsReadOrFlagged_data()
    {
        QTest::addColumn<int>("id"); // -1: a flat dark square
        QTest::addColumn<int>("grey");
        QTest::addColumn<float>("reach"); // along the sides, as the camera set's covers
        // The side of a small foreign marker printed on the cover (0: none): OpenCV reads it,
        // too small to keep, inside the covered marker's place (camera-set seed 9, CAM_0067:
        // the cover and a light cell read as ID 1023), and the place is still searched.
        QTest::addColumn<int>("blob");
        QTest::addColumn<QString>("expected"); // "read", "flagged" or "nothing"
        QTest::newRow("mid-grey cover") << 113 << 110 << 0.5f << 0 << QStringLiteral("read");
        QTest::newRow("light cover reaching far")
            << 131 << 200 << 0.6f << 0 << QStringLiteral("flagged");
        QTest::newRow("another light cover reaching far")
            << 242 << 215 << 0.6f << 0 << QStringLiteral("flagged");
        QTest::newRow("light cover, a small read on it")
            << 131 << 200 << 0.6f << 10 << QStringLiteral("flagged");
        QTest::newRow("foreign marker") << 5 << 200 << 0.6f << 0 << QStringLiteral("nothing");
        QTest::newRow("dark square, no cells")
            << -1 << 200 << 0.6f << 0 << QStringLiteral("nothing");
    }
    void aCoveredMarkerIsReadOrFlagged()
    {
        QFETCH(int, id);
        QFETCH(int, grey);
        QFETCH(float, reach);
        QFETCH(int, blob);
        QFETCH(QString, expected);
        const std::vector<cv::Point2f> corners{{150, 160}, {262, 170}, {255, 282}, {144, 274}},
            read{{420, 200}, {540, 205}, {535, 325}, {415, 320}};
        using Markers = std::vector<std::pair<int, std::vector<cv::Point2f>>>;
        cv::Mat image = test::markersInScene(id >= 0 ? Markers{{id, corners}, {101, read}}
                                                     : Markers{{101, read}});
        if (id < 0) { // a dark square on a light plate, no cells
            const cv::Point2f c = (corners[0] + corners[2]) * 0.5f;
            std::vector<cv::Point> plate, square;
            for (const cv::Point2f &p : corners)
                plate.emplace_back(c + (p - c) * 1.3f), square.emplace_back(p);
            cv::fillConvexPoly(image, plate, cv::Scalar(215), cv::LINE_AA);
            cv::fillConvexPoly(image, square, cv::Scalar(40), cv::LINE_AA);
        }
        const cv::Point2f a = corners[1], centre = (corners[0] + corners[2]) * 0.5f;
        const std::vector<cv::Point> cover{
            cv::Point(a + (a - centre) * 0.3f),
            cv::Point(a + (corners[2] - a) * reach + (a - centre) * 0.15f),
            cv::Point(a + (centre - a) * (reach * 0.9f)),
            cv::Point(a + (corners[0] - a) * reach + (a - centre) * 0.15f)};
        cv::fillConvexPoly(image, cover, cv::Scalar(grey), cv::LINE_AA);
        if (blob > 0) {
            const cv::Point2f at = a + (centre - a) * 0.25f;
            cv::Mat small = aruco::renderMarker(
                *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL")), 0, blob);
            small = small * (205.0 / 255.0) + 25;
            small.copyTo(image(cv::Rect(int(at.x) - blob / 2, int(at.y) - blob / 2, blob, blob)));
        }
        const QString file =
            m_dir.filePath(QStringLiteral("covered-%1.png")
                               .arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection plain =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QStringList labels;
        for (const Label &l : plain.labels)
            labels << QString::number(l.markerId);
        QVERIFY2(labels == QStringList{"101"}, "OpenCV reads the covered marker: not tested");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        labels.clear();
        for (const Label &l : d.labels)
            labels << QString::number(l.markerId) + u':' + l.pass;
        const bool covered = std::any_of(d.labels.cbegin(), d.labels.cend(),
                                         [&](const Label &l) { return l.markerId == id; });
        QCOMPARE(labels.size(), covered ? 2 : 1); // 101 and, if any, the right ID
        QCOMPARE(covered, expected == QLatin1String("read"));
        // Flagged: a reason placed on the marker, `marker_covered` where nothing else flags it.
        const bool otherReason =
            std::any_of(d.hints.cbegin(), d.hints.cend(), [&](const ReviewHint &h) {
                return h.reason != QLatin1String("marker_covered") &&
                       hasHintOn(d, h.reason, corners);
            });
        const bool flagged = expected == QLatin1String("flagged");
        QVERIFY2((hasHintOn(d, "marker_covered", corners) || otherReason) == flagged,
                 qPrintable(d.flags.join(u',')));
        QVERIFY2(d.flags.contains("marker_covered") == (flagged && !otherReason),
                 qPrintable(d.flags.join(u',')));
        // A read on one image only is a suggestion, which is a reason for review.
        const bool suggested = std::any_of(d.labels.cbegin(), d.labels.cend(), [](const Label &l) {
            return l.status == LabelStatus::Suggested;
        });
        QCOMPARE(d.flags.contains("needs_review"), flagged || suggested);
    }

    // Camera-set stills where a blurred marker is read by no pass, and the frame is flagged
    // there all the same (and nothing is labelled with a wrong ID):
    // - its cells fit a whitelisted code about as well as the best code of the dictionary,
    //   without the lead soft decoding needs (`rejected_candidates`);
    // - cut by the border, it shows a strong outline, every visible border cell darker than
    //   every margin cell, and light and dark cells inside, but its few smeared cells fit no code
    //   clearly (`marker_cut`).
    // The first stills of a seed render as in the whole set (tuning seeds 1-12; held-out ones
    // where their first stills render faster).
    void aBlurredMarkerNoPassReadsFlagsItsFrameThere_data()
    {
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("still");
        QTest::addColumn<int>("id");
        QTest::addColumn<QString>("reason");
        const QString fits = QStringLiteral("rejected_candidates"),
                      cut = QStringLiteral("marker_cut");
        QTest::newRow("seed 5, 111 streaked 17 px") << 5 << 29 << 111 << fits;
        QTest::newRow("seed 9, 212 streaked 26 px") << 9 << 13 << 212 << fits;
        QTest::newRow("seed 12, 121 partly covered, streaked 19 px") << 12 << 10 << 121 << fits;
        // Its square is found on the restored quarter image only.
        QTest::newRow("seed 103, 114 partly covered, streaked") << 103 << 31 << 114 << fits;
        QTest::newRow("seed 803, 204 cut, streaked") << 803 << 8 << 204 << cut;
        QTest::newRow("seed 603, 212 cut, defocused") << 603 << 34 << 212 << cut;
    }
    void aBlurredMarkerNoPassReadsFlagsItsFrameThere()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        QFETCH(QString, reason);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        QVERIFY2(frame.condition == QLatin1String("motion") ||
                     frame.condition == QLatin1String("defocus"),
                 qPrintable(frame.condition));
        const DemoMarker *marker = markerOf(frame, id);
        QVERIFY(marker);
        verifyUnreadAndFlaggedThere(frame, file, *marker, reason);
    }

    // Camera-set stills with a marker partly hidden, flagged where the marker is:
    // - a cover in a grey of the scene reaches past the marker's light margin, so the marker's
    //   dark outline runs on into the scene's: `marker_covered`, found among the clearly dark
    //   regions only (held-out seeds 402 and 1203, sharp; tuning seed 12, streaked);
    // - a marker cut by the border whose visible cells fit no code, because no square completed
    //   from what is inside reaches its hidden corners (held-out seed 1201: a sharp 166 px marker
    //   with one corner inside and a third of one side; held-out seed 101: a defocused one): a
    //   clearly printed frame around light and dark cells still gives `marker_cut` (without that
    //   rule both rows are left unflagged).
    void aPartlyHiddenMarkerInACameraStillFlagsItsFrame_data()
    {
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("still");
        QTest::addColumn<int>("id");
        QTest::addColumn<QString>("reason");
        const QString covered = QStringLiteral("marker_covered"),
                      cut = QStringLiteral("marker_cut");
        QTest::newRow("seed 402, 202 covered, sharp, 67 px") << 402 << 26 << 202 << covered;
        QTest::newRow("seed 1203, 203 covered, sharp, 37 px") << 1203 << 23 << 203 << covered;
        QTest::newRow("seed 12, 104 covered, streaked, 119 px") << 12 << 28 << 104 << covered;
        QTest::newRow("seed 1201, 141 cut, sharp, a corner inside") << 1201 << 86 << 141 << cut;
        QTest::newRow("seed 101, 131 cut, defocused") << 101 << 75 << 131 << cut;
    }
    void aPartlyHiddenMarkerInACameraStillFlagsItsFrame()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        QFETCH(QString, reason);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        // (Seed 1201's still holds a second 141, whole and read: the cut one is the one tested.)
        const bool cut = reason == QLatin1String("marker_cut");
        const DemoMarker *marker =
            markerOf(frame, id, [&](const DemoMarker &m) { return cut ? m.cut : m.occluded; });
        QVERIFY(marker);
        verifyUnreadAndFlaggedThere(frame, file, *marker, reason);
    }

    // The plain pass reads the frame with OpenCV's 13 px thresholding window and the half image
    // with the same window; a marker only the half image gives is read again on the frame around
    // it with the 23 px window, so its label has the frame's corners, not the half image's
    // doubled (2-3 px off on these). Camera-set stills whose marker the 13 px window misses.
    void aMarkerReadAtHalfSizeIsLabelledAtTheFramesResolution_data()
    {
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("still");
        QTest::addColumn<int>("id");
        QTest::newRow("seed 1, 204, 169 px") << 1 << 27 << 204;
        QTest::newRow("seed 1, 131, 95 px") << 1 << 70 << 131;
    }
    void aMarkerReadAtHalfSizeIsLabelledAtTheFramesResolution()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        const cv::Mat gray = cv::imread(file.toStdString(), cv::IMREAD_GRAYSCALE);
        QVERIFY(!gray.empty());
        const int dictionary = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
        const auto openCvRead = [&](int window,
                                    const cv::Mat &image) -> std::optional<aruco::Quad> {
            aruco::DetectorTuning tuning;
            tuning.adaptiveThreshWinSizeMin = tuning.adaptiveThreshWinSizeMax = window;
            std::vector<aruco::Quad> corners, rejected;
            std::vector<int> ids;
            aruco::Detector(dictionary, tuning).detect(image, corners, ids, rejected);
            for (size_t i = 0; i < ids.size(); ++i)
                if (ids[i] == id)
                    return corners[i];
            return std::nullopt;
        };
        // What makes the row: the frame's 13 px window misses the marker, the half image's reads
        // it.
        cv::Mat half;
        cv::resize(gray, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        QVERIFY(!openCvRead(13, gray));
        QVERIFY(openCvRead(13, half));
        const std::optional<aruco::Quad> wide = openCvRead(23, gray);
        QVERIFY(wide);
        const DemoMarker *marker = markerOf(frame, id);
        QVERIFY(marker);
        for (const char *passes : {"default", "robust"}) {
            const FrameDetection d =
                detectorFor(*MarkerSet::preset("rcll"), passes)->detectFile(1, file);
            const auto label =
                std::find_if(d.labels.cbegin(), d.labels.cend(), [&](const Label &l) {
                    return l.markerId == id && iou(l.box, boundingBox(marker->corners)) >= 0.5;
                });
            QVERIFY2(label != d.labels.cend(), passes);
            QCOMPARE(label->status, LabelStatus::Auto);
            QCOMPARE(label->pass, QStringLiteral("default"));
            for (int c = 0; c < 4; ++c)
                QVERIFY2(
                    QLineF(label->corners[c], QPointF((*wide)[size_t(c)].x, (*wide)[size_t(c)].y))
                            .length() < 0.5,
                    qPrintable(QStringLiteral("%1: corner %2").arg(QLatin1String(passes)).arg(c)));
        }
    }

    // A marker with a covered corner beside one OpenCV reads, on a photograph: soft decoding reads
    // it on the images the frame gives. Only a blurred frame is restored for that (deconvolution),
    // a sharp one whose reads are sharp is not (its restorations would only ring its textures).
    void onlyABlurredFrameIsRestored_data()
    {
        QTest::addColumn<double>("motion"); // px, at 30 degrees
        QTest::addColumn<bool>("restored");
        QTest::newRow("sharp") << 0.0 << false;
        QTest::newRow("streaked 9 px") << 9.0 << true;
    }
    void onlyABlurredFrameIsRestored()
    {
        QFETCH(double, motion);
        QFETCH(bool, restored);
        const std::vector<cv::Point2f> covered{{250, 170}, {362, 178}, {355, 290}, {246, 284}};
        cv::Mat image = test::markersOnPhoto(
            {{113, covered}, {101, {{430, 160}, {590, 165}, {586, 320}, {428, 318}}}},
            QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg"));
        QVERIFY(!image.empty());
        const cv::Point2f a = covered[0], centre = (covered[0] + covered[2]) * 0.5f;
        const std::vector<cv::Point> wedge{
            cv::Point(a + (a - centre) * 0.3f), cv::Point(a + (covered[1] - a) * 0.45f),
            cv::Point(a + (centre - a) * 0.4f), cv::Point(a + (covered[3] - a) * 0.45f)};
        cv::fillConvexPoly(image, wedge, cv::Scalar(190), cv::LINE_AA);
        if (motion > 0)
            blur::motion(image, motion, 30);
        const QString file = m_dir.filePath(QStringLiteral("restored-or-not-%1.png").arg(motion));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QStringList passes;
        for (const Label &l : d.labels)
            passes << QString::number(l.markerId) + u':' + l.pass;
        const auto labelOf = [&](int id) {
            return std::find_if(d.labels.cbegin(), d.labels.cend(),
                                [id](const Label &l) { return l.markerId == id; });
        };
        QVERIFY2(labelOf(101) != d.labels.cend() && labelOf(113) != d.labels.cend(),
                 qPrintable(passes.join(u' ')));
        QCOMPARE(d.flags.contains("blurred"), restored);
        // The covered marker is read on every image there is: restored ones only if restored.
        const QString read = labelOf(113)->pass;
        QVERIFY2(read.contains("soft_full"), qPrintable(read));
        QVERIFY2(read.contains("deblurred") == restored, qPrintable(passes.join(u' ')));
    }

    // A flat dark square on a light plate, cut by the border where a marker would be (a shadow,
    // a window, a dark sign), next to a marker that is read: no cell pattern, so no marker_cut,
    // and the frame stays out of the review queue. (With few cells inside, noise on a flat
    // region fits some code by chance.)
    void aFlatDarkSquareAtTheBorderIsNoCutMarker_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::addColumn<double>("motion"); // px, at 30 degrees: searched on the restored image
        const std::vector<cv::Point2f> sideInside{{580, 150}, {664, 158}, {662, 300}, {578, 296}};
        QTest::newRow("a side inside") << sideInside << 0.0;
        QTest::newRow("a corner inside, one side far past the border")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << 0.0;
        QTest::newRow("two corners cut off by one border")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << 0.0;
        QTest::newRow("a side inside, streaked 24 px") << sideInside << 24.0;
        // Blurred frames: their cut squares count without a code that fits, on their outline,
        // ring and cells alone.
        QTest::newRow("a side inside, streaked 12 px") << sideInside << 12.0;
        QTest::newRow("a corner inside, one side far past the border, streaked 12 px")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << 12.0;
        QTest::newRow("two corners cut off by one border, streaked 12 px")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << 12.0;
    }
    void aFlatDarkSquareAtTheBorderIsNoCutMarker()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        QFETCH(double, motion);
        cv::Mat image = test::flatSquareInScene(corners);
        const cv::Mat read = test::imageWithMarker(102, 110, 0, 0, 150, 150);
        read.copyTo(image(cv::Rect(250, 60, 150, 150)));
        if (motion > 0)
            blur::motion(image, motion, 30);
        const QString file = m_dir.filePath(
            QStringLiteral("flat-%1.png").arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QCOMPARE(d.labels.size(), 1);
        QCOMPARE(d.labels.first().markerId, 102);
        QVERIFY2(!d.flags.contains("marker_cut"), qPrintable(d.flags.join(u',')));
        QVERIFY2(!d.flags.contains("needs_review"), qPrintable(d.flags.join(u',')));
    }

    // A streaked marker cut by the border next to one that is read: the cut square is found on
    // the restored half image, where ringing brightens its border cells and darkens its margin,
    // so its rings separate less than on a sharp frame. Each row fails at the sharp frame's
    // separation (0.6).
    void aStreakedCutMarkerBesideAReadOneFlagsItsFrame_data()
    {
        QTest::addColumn<float>("left");
        QTest::addColumn<int>("side");
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::newRow("84 px, two thirds inside, streak 30 px at 30°")
            << 580.f << 84 << 30.0 << 30.0;
        QTest::newRow("60 px, two thirds inside, streak 24 px at 100°")
            << 600.f << 60 << 24.0 << 100.0;
        QTest::newRow("110 px, a third inside, streak 30 px at 30°")
            << 600.f << 110 << 30.0 << 30.0;
    }
    void aStreakedCutMarkerBesideAReadOneFlagsItsFrame()
    {
        QFETCH(float, left);
        QFETCH(int, side);
        QFETCH(double, motion);
        QFETCH(double, angle);
        const float s = float(side);
        const std::vector<cv::Point2f> cut{
            {left, 150}, {left + s, 158}, {left + s - 2, 152 + s}, {left - 2, 146 + s}};
        cv::Mat image = test::markersInScene(
            {{113, cut}, {201, {{100, 100}, {240, 104}, {238, 244}, {98, 240}}}});
        blur::motion(image, motion, angle);
        const QString file = m_dir.filePath(
            QStringLiteral("cut-%1.png").arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QCOMPARE(d.labels.size(), 1);
        QCOMPARE(d.labels.first().markerId, 201);
        QCOMPARE(d.labels.first().status, LabelStatus::Auto);
        QVERIFY2(d.flags.contains(QLatin1String(flag::NeedsReview)),
                 qPrintable(d.flags.join(u',')));
        QVERIFY2(hasHintOn(d, QLatin1String(flag::MarkerCut), cut), qPrintable(d.flags.join(u',')));
    }

    // A streaked marker OpenCV reads only on the restored half image (too small for the quarter,
    // too streaked for the frame): the frame itself restored around it, at full size, is the
    // second image, and its cells must read the same ID clearly. Then the label is automatic and
    // the frame a hard example; a foreign marker there is read as no marker of the set.
    void aRestoredReadIsCheckedOnTheFrameRestored_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<int>("side");
        QTest::addColumn<bool>("automatic");
        QTest::newRow("44 px, streak 16 px") << 113 << 44 << true;
        QTest::newRow("60 px, streak 16 px") << 113 << 60 << true;
        QTest::newRow("a foreign marker, 44 px") << 555 << 44 << false;
    }
    void aRestoredReadIsCheckedOnTheFrameRestored()
    {
        QFETCH(int, id);
        QFETCH(int, side);
        QFETCH(bool, automatic);
        const float x = 300, y = 200, s = float(side);
        cv::Mat image = test::markerInScene(
            id, {{x, y}, {x + s, y + 2}, {x + s - 2, y + s}, {x - 1, y + s - 1}});
        blur::motion(image, 16, 0);
        const QString file = m_dir.filePath(QStringLiteral("restored-%1-%2.png").arg(id).arg(side));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        if (!automatic) {
            QVERIFY2(d.labels.isEmpty(), qPrintable(d.labels.value(0).pass));
            return;
        }
        QCOMPARE(d.labels.size(), 1);
        const Label &l = d.labels.first();
        QCOMPARE(l.markerId, id);
        QVERIFY2(l.pass.startsWith("deblurred_half+") && l.pass.contains("soft_deblurred_full"),
                 qPrintable(l.pass));
        QCOMPARE(l.status, LabelStatus::Auto);
        QVERIFY2(!d.flags.contains("needs_review"), qPrintable(d.flags.join(u',')));
        QVERIFY(d.flags.contains("blurred"));
    }

    // A small marker next to a large one OpenCV reads, blurred alike: nothing says the frame is
    // unreadable, so only evidence at the small marker can label it or flag the frame.
    // - Streaked: restored at half size its outline is ragged (ringing, its own light cells) and
    //   OpenCV's polygon test drops it; a rectangle fitted to the restored dark region is read
    //   or is evidence.
    // - Defocused: the streak's deconvolution leaves a disc's blur; the disc's undoes it.
    // Each row fails without its part: the first three without the restored rectangles, the
    // next three without the disc, the last two where a one-image read does not wait.
    void aSmallBlurredMarkerBesideAReadOneIsFoundOrFlagged_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("labelled"); // else labelled or flagged at the marker
        QTest::newRow("32 px, streak 12 px at 35°") << 32 << 12.0 << 35.0 << 0.0 << true;
        QTest::newRow("36 px, streak 24 px at 120°") << 36 << 24.0 << 120.0 << 0.0 << true;
        QTest::newRow("28 px, streak 24 px at 0°") << 28 << 24.0 << 0.0 << 0.0 << false;
        QTest::newRow("44 px, defocus 7") << 44 << 0.0 << 0.0 << 7.0 << true;
        QTest::newRow("40 px, defocus 6") << 40 << 0.0 << 0.0 << 6.0 << false;
        QTest::newRow("36 px, defocus 6") << 36 << 0.0 << 0.0 << 6.0 << false;
        // OpenCV reads it on one restored image only; soft decoding reads it on three (or two):
        // one image's read waits for soft decoding before it is a suggestion.
        QTest::newRow("44 px, streak 12 px at 35°, read once") << 44 << 12.0 << 35.0 << 0.0 << true;
        QTest::newRow("36 px, defocus 4, read once") << 36 << 0.0 << 0.0 << 4.0 << true;
    }
    void aSmallBlurredMarkerBesideAReadOneIsFoundOrFlagged()
    {
        QFETCH(int, side);
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, labelled);
        const auto square = [](float x, float y, float s) {
            return std::vector<cv::Point2f>{
                {x, y}, {x + s, y + 3}, {x + s - 3, y + s}, {x - 1, y + s - 1}};
        };
        const std::vector<cv::Point2f> small = square(400, 250, float(side));
        cv::Mat image = test::markersInScene({{113, square(80, 80, 140)}, {201, small}});
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        const QString file =
            m_dir.filePath(QStringLiteral("small-%1-%2-%3.png").arg(side).arg(motion).arg(defocus));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY(d.ok);
        Corners truth;
        for (int i = 0; i < 4; ++i)
            truth[i] = QPointF(small[size_t(i)].x, small[size_t(i)].y);
        const QRectF smallBox = boundingBox(truth);
        const QString said = d.flags.join(u',') + QStringLiteral("; ") + [&] {
            QStringList l;
            for (const Label &label : d.labels)
                l << QStringLiteral("%1 %2").arg(label.markerId).arg(label.pass);
            return l.join(u',');
        }();
        bool big = false, smallAuto = false, smallSuggested = false;
        for (const Label &l : d.labels) {
            const bool atSmall = iou(l.box, smallBox) >= 0.5;
            QVERIFY2(l.markerId == (atSmall ? 201 : 113), qPrintable(said)); // never a wrong ID
            big |= !atSmall && l.status == LabelStatus::Auto;
            smallAuto |= atSmall && l.status == LabelStatus::Auto;
            smallSuggested |= atSmall && l.status == LabelStatus::Suggested;
        }
        QVERIFY2(big, qPrintable(said));
        if (labelled) {
            QVERIFY2(smallAuto, qPrintable(said));
            QVERIFY2(!d.flags.contains(QLatin1String(flag::NeedsReview)), qPrintable(said));
            return;
        }
        if (smallAuto)
            return; // found: better than flagged
        bool hinted = smallSuggested;
        for (const ReviewHint &h : d.hints)
            hinted |= smallBox.intersects(boundingBox(h.corners));
        QVERIFY2(d.flags.contains(QLatin1String(flag::NeedsReview)), qPrintable(said));
        QVERIFY2(hinted, qPrintable(said)); // pointing at the small marker
    }

    void unknownDictionaryIsAnError()
    {
        DetectorConfig config;
        config.markers = MarkerSet::fromIds("DICT_9X9_7", {1});
        QString error;
        QVERIFY(!FrameDetector::create(config, &error));
        QVERIFY(error.contains("DICT_9X9_7") && error.contains("DICT_ARUCO_ORIGINAL"));
        QVERIFY(isKnownDictionary("dict_6x6_250"));
        QCOMPARE(allMarkerIds("DICT_4X4_50").size(), 50);
    }

    void unreadableFileIsAFailedFrame()
    {
        test::writeBytes(m_dir.filePath("broken.jpg"), "garbage");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"))->detectFile(3, m_dir.filePath("broken.jpg"));
        QVERIFY(!d.ok);
        QCOMPARE(d.frameId, 3);
        QVERIFY(!d.error.isEmpty());
    }

    // Images too small for a marker are detected (nothing found), never an error, with both
    // pass sets: a throw there once ended the rest of an annotate run.
    void tinyImagesAreFramesWithoutMarkers_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::addColumn<QString>("passes");
        for (const char *passes : {"default", "robust"})
            for (const QSize size :
                 {QSize(1, 1), QSize(2, 2), QSize(1, 300), QSize(300, 3), QSize(39, 39)})
                QTest::addRow("%s %dx%d", passes, size.width(), size.height())
                    << size << QString::fromLatin1(passes);
    }
    void tinyImagesAreFramesWithoutMarkers()
    {
        QFETCH(QSize, size);
        QFETCH(QString, passes);
        const QString file =
            m_dir.filePath(QStringLiteral("tiny-%1x%2.png").arg(size.width()).arg(size.height()));
        test::writeBytes(file, test::encode(cv::Mat(size.height(), size.width(), CV_8UC3,
                                                    cv::Scalar(30, 200, 90)),
                                            ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), passes)->detectFile(5, file);
        QVERIFY2(d.ok, qPrintable(d.error));
        QCOMPARE(d.width, size.width());
        QVERIFY(d.labels.isEmpty());
    }

    void configRoundTrip()
    {
        DetectorConfig config;
        config.markers = *MarkerSet::preset("rcll");
        config.minMarkerSide = 33;
        const std::optional<DetectorConfig> back = DetectorConfig::fromJson(config.toJson());
        QVERIFY(back);
        QCOMPARE(back->minMarkerSide, 33);
        QCOMPARE(back->markers, config.markers);
        QCOMPARE(config.toJson().value("opencv").toString(), openCvVersion());
    }
};

QTEST_GUILESS_MAIN(TestFrameDetector)
#include "tst_framedetector.moc"
