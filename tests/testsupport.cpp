#include "testsupport.h"

#include <QSignalSpy>

#include "detection/arucoadapter.h"
#include "jobs/importjob.h"

#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTest>
#include <QtEndian>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

namespace markerlabel::test {

QList<DemoFrame> makeDemo(const QString &dir, bool full, quint64 seed)
{
    DemoOptions options;
    options.seed = seed;
    if (!full) {
        options.stills = 16;
        options.sequenceLength = 8;
    }
    QString error;
    QList<DemoFrame> frames = DemoGenerator::generate(dir, options, &error);
    if (frames.isEmpty())
        qFatal("demo generation failed: %s", qPrintable(error));
    return frames;
}

QString realDataDir()
{
    return QStringLiteral(MARKERLABEL_TEST_DATA "/realdata");
}

QString rosbagsDir()
{
    const QString dir =
        QDir::cleanPath(QStringLiteral(MARKERLABEL_TEST_DATA "/../../../shared/rosbags"));
    return QFileInfo::exists(dir + QStringLiteral("/ground_truth.json")) ? dir : QString();
}

QStringList filesUnder(const QString &dir)
{
    QStringList files;
    QDirIterator it(dir, QDir::Files | QDir::Hidden | QDir::System, QDirIterator::Subdirectories);
    while (it.hasNext())
        files << QDir(dir).relativeFilePath(it.next());
    files.sort();
    return files;
}

QByteArray fileHash(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return "unreadable";
    return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha1).toHex();
}

QMap<QString, QByteArray> snapshot(const QString &dir)
{
    QMap<QString, QByteArray> result;
    QDirIterator it(dir, QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden | QDir::System,
                    QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString path = it.next();
        const QFileInfo info(path);
        const QString rel = QDir(dir).relativeFilePath(path);
        if (info.isSymLink())
            result.insert(rel, "link:" + info.symLinkTarget().toUtf8());
        else if (info.isDir())
            result.insert(rel, "dir");
        else
            result.insert(rel, fileHash(path));
    }
    return result;
}

CliRun runCli(const QStringList &args, int timeoutMs)
{
    QProcess p;
    p.start(QStringLiteral(MARKERLABEL_CLI), args);
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        return {-2, QString::fromUtf8(p.readAllStandardOutput()), QStringLiteral("timed out")};
    }
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

FrameDetection detectionWithLabel(qint64 frameId, int markerId)
{
    FrameDetection d;
    d.frameId = frameId;
    d.ok = true;
    d.width = 640;
    d.height = 480;
    d.sharpness = 123.5;
    d.file = {4096, 1, QByteArray(32, 'a')}; // as read (merge takes only frames that have one)
    Label l;
    l.markerId = markerId;
    l.classIndex = 0;
    l.corners = {QPointF(10, 10), QPointF(50, 12), QPointF(48, 52), QPointF(9, 50)};
    l.box = boundingBox(l.corners);
    l.pass = QStringLiteral("default");
    d.labels.append(l);
    d.flags = {QStringLiteral("needs_review"), QStringLiteral("low_sharpness")};
    return d;
}
bool writeOldProject(const QString &file, int version, const QStringList &statements,
                     QString *error)
{
    if (!ProjectStore::createAtVersion(file, version, error))
        return false;
    const QString connection = QStringLiteral("old-v%1").arg(version);
    bool ok = true;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(file);
        ok = db.open();
        QSqlQuery q(db);
        for (const QString &sql : statements)
            if (ok && !q.exec(sql)) {
                *error = q.lastError().text();
                ok = false;
            }
        db.close();
    }
    QSqlDatabase::removeDatabase(connection);
    return ok;
}

QString reportSchemaProblems(const QString &report, bool lines)
{
    const QString clients = QStringLiteral(MARKERLABEL_NODE_CLIENTS);
    if (!QFileInfo::exists(clients + QStringLiteral("/node_modules/ajv")))
        return qEnvironmentVariableIsSet("CI")
                   ? QStringLiteral("tests/node/node_modules is missing")
                   : QString(); // a developer's machine without the clients: nothing to say
    QProcess p;
    p.setWorkingDirectory(clients);
    QStringList args{QStringLiteral("validate_json.mjs"),
                     QStringLiteral(MARKERLABEL_REPORT_SCHEMA)};
    if (lines)
        args << QStringLiteral("--lines");
    p.start(QStringLiteral("node"), args << report);
    if (!p.waitForFinished(60000))
        return QStringLiteral("the validator did not finish");
    return p.exitCode() == 0 ? QString() : QString::fromUtf8(p.readAllStandardOutput());
}

bool damageTablePage(const QString &project, const QString &table, bool zeroes)
{
    int page = 0, pageSize = 0;
    const QString connection = QStringLiteral("damage-") + project;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), connection);
        db.setDatabaseName(project);
        if (!db.open())
            return false;
        QSqlQuery q(db);
        if (q.exec(QStringLiteral("PRAGMA page_size")) && q.next())
            pageSize = q.value(0).toInt();
        if (q.exec(QStringLiteral("SELECT rootpage FROM sqlite_master WHERE name = '%1'")
                       .arg(table)) &&
            q.next())
            page = q.value(0).toInt();
        q.finish();
        db.close();
    }
    QSqlDatabase::removeDatabase(connection);
    if (page <= 1 || pageSize <= 0)
        return false;
    QFile f(project);
    if (!f.open(QIODevice::ReadWrite) || !f.seek(qint64(page - 1) * pageSize + 8))
        return false;
    QByteArray bytes(pageSize - 8, '\0');
    if (!zeroes)
        for (qsizetype i = 0; i < bytes.size(); ++i)
            bytes[i] = char((i * 131 + 7) % 251);
    return f.write(bytes) == bytes.size();
}

void writeBytes(const QString &path, const QByteArray &bytes)
{
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size())
        qFatal("cannot write %s", qPrintable(path));
}

QByteArray encode(const cv::Mat &image, const char *extension)
{
    std::vector<uchar> buffer;
    cv::imencode(extension, image, buffer);
    return QByteArray(reinterpret_cast<const char *>(buffer.data()), qsizetype(buffer.size()));
}

QByteArray jpegWithExifOrientation(const cv::Mat &image, int orientation)
{
    const QByteArray jpeg = encode(image, ".jpg");
    // APP1 "Exif": little-endian TIFF header, one IFD with one entry: Orientation (0x0112, SHORT).
    QByteArray tiff;
    tiff.append("II*\0", 4);
    tiff.append("\x08\x00\x00\x00", 4); // IFD at offset 8
    tiff.append("\x01\x00", 2);         // one entry
    tiff.append("\x12\x01\x03\x00\x01\x00\x00\x00", 8);
    tiff.append(char(orientation));
    tiff.append("\x00\x00\x00", 3);
    tiff.append("\x00\x00\x00\x00", 4); // no next IFD
    QByteArray app1("Exif\0\0", 6);
    app1.append(tiff);
    QByteArray segment("\xFF\xE1", 2);
    const quint16 length = quint16(app1.size() + 2);
    segment.append(char(length >> 8)).append(char(length & 0xFF));
    segment.append(app1);
    return jpeg.left(2) + segment + jpeg.mid(2);
}

namespace {
quint32 crc32Of(const QByteArray &data)
{
    quint32 crc = 0xFFFFFFFFu;
    for (char c : data) {
        crc ^= uchar(c);
        for (int k = 0; k < 8; ++k)
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}
} // namespace

QByteArray pngHeaderClaiming(quint32 width, quint32 height)
{
    QByteArray png("\x89PNG\r\n\x1a\n", 8);
    QByteArray ihdr("IHDR", 4);
    const quint32 w = qToBigEndian(width), h = qToBigEndian(height);
    ihdr.append(reinterpret_cast<const char *>(&w), 4)
        .append(reinterpret_cast<const char *>(&h), 4);
    ihdr.append("\x08\x02\x00\x00\x00", 5); // 8-bit RGB
    const quint32 length = qToBigEndian(quint32(13));
    const quint32 crc = qToBigEndian(crc32Of(ihdr));
    png.append(reinterpret_cast<const char *>(&length), 4)
        .append(ihdr)
        .append(reinterpret_cast<const char *>(&crc), 4);
    png.append(QByteArray(64, '\0')); // a little garbage where IDAT would be
    return png;
}

QByteArray imageClaiming(const char *extension, quint16 width, quint16 height)
{
    const cv::Mat small(64, 64, CV_8UC3, cv::Scalar(90, 140, 40));
    std::vector<uchar> encoded;
    cv::imencode(extension, small, encoded);
    QByteArray bytes(reinterpret_cast<const char *>(encoded.data()), qsizetype(encoded.size()));
    if (bytes.startsWith("\xff\xd8")) { // the SOF0 marker's height and width
        const qsizetype sof = bytes.indexOf("\xff\xc0");
        bytes[sof + 5] = char(height >> 8), bytes[sof + 6] = char(height & 0xff);
        bytes[sof + 7] = char(width >> 8), bytes[sof + 8] = char(width & 0xff);
        return bytes;
    }
    // TIFF (little-endian): the first IFD's ImageWidth and ImageLength entries.
    auto le16 = [&](qsizetype at) {
        return quint16(quint8(bytes[at]) | quint8(bytes[at + 1]) << 8);
    };
    const qsizetype ifd = qsizetype(le16(4)) | qsizetype(le16(6)) << 16;
    for (int i = 0; i < le16(ifd); ++i) {
        const qsizetype e = ifd + 2 + 12 * i;
        const quint16 tag = le16(e), type = le16(e + 2);
        if (tag != 256 && tag != 257)
            continue;
        const quint16 value = tag == 256 ? width : height;
        bytes[e + 8] = char(value & 0xff), bytes[e + 9] = char(value >> 8);
        if (type == 4)
            bytes[e + 10] = bytes[e + 11] = 0;
    }
    return bytes;
}

cv::Mat imageWithMarker(int id, int side, int x, int y, int w, int h)
{
    cv::Mat image(h, w, CV_8UC1, cv::Scalar(200));
    const int dict = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    const int quiet = side / 4;
    const cv::Rect paper =
        cv::Rect(x - quiet, y - quiet, side + 2 * quiet, side + 2 * quiet) & cv::Rect(0, 0, w, h);
    image(paper).setTo(255);
    aruco::renderMarker(dict, id, side).copyTo(image(cv::Rect(x, y, side, side)));
    return image;
}

namespace {
// A camera's sensor noise: Gaussian, 4 grey levels, from a fixed seed.
cv::Mat withSensorNoise(const cv::Mat &image, int seed)
{
    cv::Mat noise(image.size(), CV_16S);
    cv::RNG rng{uint64(seed)};
    rng.fill(noise, cv::RNG::NORMAL, 0, 4);
    cv::Mat noisy;
    cv::add(image, noise, noisy, cv::noArray(), CV_8U);
    return noisy;
}
} // namespace

cv::Mat markerInScene(int id, const std::vector<cv::Point2f> &corners, cv::Size size)
{
    return markersInScene({{id, corners}}, size);
}

namespace {
cv::Mat withMarkers(cv::Mat image,
                    const std::vector<std::pair<int, std::vector<cv::Point2f>>> &markers)
{
    const cv::Size size = image.size();
    const int dict = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    constexpr int cell = 20, side = 7 * cell;
    for (const auto &[id, corners] : markers) {
        cv::Mat plate(side + 2 * cell, side + 2 * cell, CV_8U, cv::Scalar(230));
        cv::Mat marker = aruco::renderMarker(dict, id, side);
        marker = marker * (205.0 / 255.0) + 25; // ink is never black, the plate never white
        marker.copyTo(plate(cv::Rect(cell, cell, side, side)));
        const std::array<cv::Point2f, 4> printed{
            cv::Point2f(cell, cell), cv::Point2f(cell + side, cell),
            cv::Point2f(cell + side, cell + side), cv::Point2f(cell, cell + side)};
        cv::warpPerspective(plate, image,
                            cv::getPerspectiveTransform(printed.data(), corners.data()), size,
                            cv::INTER_AREA, cv::BORDER_TRANSPARENT);
    }
    return withSensorNoise(image, 7);
}
} // namespace

cv::Mat markersInScene(const std::vector<std::pair<int, std::vector<cv::Point2f>>> &markers,
                       cv::Size size)
{
    cv::Mat image(size, CV_8U);
    for (int y = 0; y < size.height; ++y)
        image.row(y).setTo(70 + 60 * y / std::max(1, size.height - 1));
    return withMarkers(image, markers);
}

cv::Mat markersOnPhoto(const std::vector<std::pair<int, std::vector<cv::Point2f>>> &markers,
                       const QString &photo, cv::Size size)
{
    const cv::Mat read = cv::imread(photo.toStdString(), cv::IMREAD_GRAYSCALE);
    if (read.empty())
        return {};
    cv::Mat image;
    cv::resize(read, image, size, 0, 0, cv::INTER_AREA);
    return withMarkers(image, markers);
}

cv::Mat flatSquareInScene(const std::vector<cv::Point2f> &corners, cv::Size size)
{
    cv::Mat image = markerInScene(101, corners, size);
    std::vector<cv::Point> square;
    for (const cv::Point2f &p : corners)
        square.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::fillConvexPoly(image, square, cv::Scalar(35), cv::LINE_AA);
    return withSensorNoise(image, 11); // the square's own noise
}

CornerErrors cornerErrors(const std::vector<cv::Point2f> &found,
                          const std::vector<cv::Point2f> &truth, const cv::Rect &visible)
{
    CornerErrors best;
    for (size_t shift = 0; shift < 4 && found.size() == 4 && truth.size() == 4; ++shift)
        for (const bool reversed : {false, true}) {
            CornerErrors errors{0, 0};
            for (size_t i = 0; i < 4; ++i) {
                const size_t j = reversed ? (shift + 4 - i) % 4 : (shift + i) % 4;
                const double e = cv::norm(found[j] - truth[i]);
                errors.all = std::max(errors.all, e);
                if (visible.contains(cv::Point(truth[i])))
                    errors.inside = std::max(errors.inside, e);
            }
            if (errors.all < best.all)
                best = errors;
        }
    return best;
}

double cornerError(const std::vector<cv::Point2f> &found, const std::vector<cv::Point2f> &truth)
{
    return cornerErrors(found, truth, cv::Rect()).all;
}

bool runToEnd(Job &job, int timeoutMs)
{
    QSignalSpy finished(&job, &Job::finished);
    job.start();
    return finished.size() > 0 || finished.wait(timeoutMs);
}

bool runningAsRoot()
{
    return ::geteuid() == 0;
}

QList<CorpusFile> writeImageCorpus(const QString &dir)
{
    QDir().mkpath(dir + QStringLiteral("/sub dir"));
    cv::Mat marked = imageWithMarker(131, 120, 150, 100);
    if (marked.channels() == 1)
        cv::cvtColor(marked, marked, cv::COLOR_GRAY2BGR);
    const QByteArray jpeg = encode(marked, ".jpg");
    const QByteArray png = encode(marked, ".png");
    cv::Mat deep;
    marked.convertTo(deep, CV_16UC3, 257);
    cv::Mat grey;
    cv::cvtColor(marked, grey, cv::COLOR_BGR2GRAY);
    cv::Mat rgba;
    cv::cvtColor(marked, rgba, cv::COLOR_BGR2BGRA);
    QList<CorpusFile> files{
        {QStringLiteral("zero.jpg"), false, -1, QStringLiteral("empty file")},
        {QStringLiteral("truncated.jpg"), false, -1, QStringLiteral("truncated")},
        {QStringLiteral("truncated.png"), false, -1, QString()},
        {QStringLiteral("notes.jpg"), false, -1, QStringLiteral("not an image")},
        {QStringLiteral("bomb.png"), false, -1, QStringLiteral("limit")},
        {QStringLiteral("dangling.jpg"), false, -1, QStringLiteral("broken symbolic link")},
        {QStringLiteral("really-png.jpg"), true, 131, {}},
        {QStringLiteral("dot.png"), true, -1, {}},
        {QStringLiteral("deep16.png"), true, 131, {}},
        {QStringLiteral("cmyk.jpg"), true, 131, {}},
        {QStringLiteral("grey.png"), true, 131, {}},
        {QStringLiteral("alpha.png"), true, 131, {}},
        {QStringLiteral("exif-rotated.jpg"), true, 131, {}},
        {QStringLiteral("sub dir/Ärger mit Marker ü.jpg"), true, 131, {}},
    };
    const QString d = dir + u'/';
    writeBytes(d + QStringLiteral("zero.jpg"), QByteArray());
    writeBytes(d + QStringLiteral("truncated.jpg"), jpeg.left(jpeg.size() / 2));
    writeBytes(d + QStringLiteral("truncated.png"), png.left(png.size() / 2));
    writeBytes(d + QStringLiteral("notes.jpg"), "just some text\n");
    writeBytes(d + QStringLiteral("bomb.png"), pngHeaderClaiming(30000, 30000));
    QFile::link(d + QStringLiteral("nowhere.jpg"), d + QStringLiteral("dangling.jpg"));
    QFile::link(dir, d + QStringLiteral("sub dir/loop")); // walking into it leads back here
    writeBytes(d + QStringLiteral("really-png.jpg"), png);
    writeBytes(d + QStringLiteral("dot.png"),
               encode(cv::Mat(1, 1, CV_8UC3, cv::Scalar(9, 9, 9)), ".png"));
    writeBytes(d + QStringLiteral("deep16.png"), encode(deep, ".png"));
    QFile::copy(QStringLiteral(MARKERLABEL_TEST_DATA "/corpus/cmyk-marker-131.jpg"),
                d + QStringLiteral("cmyk.jpg"));
    writeBytes(d + QStringLiteral("grey.png"), encode(grey, ".png"));
    writeBytes(d + QStringLiteral("alpha.png"), encode(rgba, ".png"));
    writeBytes(d + QStringLiteral("exif-rotated.jpg"), jpegWithExifOrientation(marked, 6));
    writeBytes(d + QStringLiteral("sub dir/Ärger mit Marker ü.jpg"), jpeg);
    if (!runningAsRoot()) {
        writeBytes(d + QStringLiteral("locked.png"), png);
        QFile::setPermissions(d + QStringLiteral("locked.png"), QFileDevice::WriteOwner);
        files.append({QStringLiteral("locked.png"), false, -1, QStringLiteral("cannot read")});
    }
    return files;
}

int addImported(ProjectStore &store, const QStringList &inputs)
{
    ImportJob job(&store, inputs, ImportOptions{});
    if (!runToEnd(job) || job.hasFailed())
        return 0;
    return job.outcome().added;
}

} // namespace markerlabel::test
