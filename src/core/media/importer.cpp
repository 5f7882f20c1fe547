#include "media/importer.h"

#include "bag/rosbag.h"
#include "files/contenthash.h"
#include "files/regularfile.h"
#include "media/bagimporter.h"
#include "media/framewriter.h"
#include "media/imageio.h"
#include "media/naturalsort.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QSet>

#include <algorithm>
#include <cerrno>

#include <dirent.h>
#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace markerlabel {

namespace {
QString seriesKey(const QFileInfo &info)
{
    const NumberedName name = splitNumberedName(info.fileName());
    if (name.number < 0)
        return {};
    return QStringLiteral("series:%1/%2|%3").arg(info.absolutePath(), name.prefix, name.suffix);
}

// Qt lists only names it can decode as UTF-8; the others would vanish without a word. They are
// found here from the raw bytes and named (as \xNN for the bytes that are not UTF-8).
QStringList undecodableNames(const QString &folder)
{
    QStringList names;
    DIR *dir = ::opendir(QFile::encodeName(folder).constData());
    if (!dir)
        return names;
    while (const dirent *entry = ::readdir(dir)) {
        const QByteArray raw(entry->d_name);
        if (QString::fromUtf8(raw).toUtf8() == raw)
            continue;
        QString escaped;
        for (const char byte : raw)
            escaped += quint8(byte) < 0x80
                           ? QString(QChar(byte))
                           : QStringLiteral("\\x%1").arg(quint8(byte), 2, 16, QChar(u'0'));
        names << escaped;
    }
    ::closedir(dir);
    std::sort(names.begin(), names.end());
    return names;
}

const QString kNotUtf8 =
    QStringLiteral("its name is not valid UTF-8, which MarkerLabel cannot open by name; rename "
                   "it (e.g. convmv -f latin1 -t utf8 --notest) to import it");
const QString kNotUtf8Argument =
    QStringLiteral("its name is not valid UTF-8 or holds U+FFFD (which stands in for such "
                   "bytes), so it cannot be told from other names; rename it (e.g. convmv -f "
                   "latin1 -t utf8 --notest) to import it");

NewFrame stillFrame(const QFileInfo &info, const QString &displayName)
{
    NewFrame f;
    f.absolutePath = info.absoluteFilePath();
    f.displayName = displayName;
    f.groupKey = seriesKey(info);
    f.groupOrder = f.groupKey.isEmpty() ? -1 : splitNumberedName(info.fileName()).number;
    return f;
}
} // namespace

Importer::Importer(ImportOptions options)
    : m_options(std::move(options))
{
    if (m_options.every < 1)
        m_options.every = 1;
}

std::optional<Shard> parseShard(const QString &text, QString *error)
{
    const QStringList parts = text.split(u'/');
    bool okIndex = false;
    bool okCount = false;
    const Shard shard{parts.value(0).toInt(&okIndex), parts.value(1).toInt(&okCount)};
    if (parts.size() != 2 || !okIndex || !okCount || shard.count < 1 || shard.index < 1 ||
        shard.index > shard.count) {
        if (error)
            *error = QStringLiteral("'%1' is not a shard: give i/n with 1 <= i <= n, e.g. 1/4")
                         .arg(text);
        return std::nullopt;
    }
    return shard;
}

ImportResult Importer::collect(const QStringList &inputs, const Progress &progress) const
{
    // Everything is listed first (cheap), so that every shard sees the same order.
    struct Unit {
        QString video;
        NewFrame still;
    };
    QList<Unit> units;
    QStringList bags;                // every shard reads each bag, for its slice of time
    QHash<QString, QString> givenAs; // a bag reached through a link -> the name it was given by
    ImportResult result;
    for (const QString &input : inputs) {
        const QFileInfo info(input);
        // One spelling per input: "frames/", "./frames" and a link to it are the same source.
        const QString path = info.exists() ? info.canonicalFilePath() : info.absoluteFilePath();
        if (input.contains(QChar::ReplacementCharacter)) {
            // Qt read bytes that are not UTF-8 as U+FFFD: the name may be another file's.
            result.problems.append({input, kNotUtf8Argument});
        } else if (info.exists() && RosBag::isBagPath(input)) {
            if (!bags.contains(path))
                bags << path;
            if (info.isSymLink())
                givenAs.insert(path, input);
        } else if (!info.exists()) {
            struct stat st {};
            const bool loop =
                ::stat(QFile::encodeName(input).constData(), &st) != 0 && errno == ELOOP;
            result.problems.append(
                {input, loop ? QStringLiteral("symbolic link loop (it leads back to itself)")
                        : info.isSymLink() ? QStringLiteral("broken symbolic link")
                                           : QStringLiteral("does not exist")});
        } else if (info.isDir()) {
            ImportResult folder;
            addFolder(path, folder);
            result.problems += folder.problems;
            result.skippedFiles += folder.skippedFiles;
            result.notes += folder.notes;
            result.sources << Source{SourceKind::Folder, path, {}, {}};
            for (const NewFrame &f : std::as_const(folder.frames))
                units.append({{}, f});
        } else if (const QString reason = notRegularFileReason(path); !reason.isEmpty()) {
            result.problems.append({input, reason});
        } else if (hasVideoSuffix(input)) {
            units.append({path, {}});
        } else if (hasImageSuffix(input)) {
            result.sources << Source{SourceKind::Image, path, {}, {}};
            units.append({{}, stillFrame(QFileInfo(path), info.fileName())});
        } else {
            result.problems.append(
                {input,
                 QStringLiteral("unsupported file type '.%1' (images: %2; videos: %3; ROS bags: %4 "
                                "or a rosbag2 folder)")
                     .arg(info.suffix(), imageSuffixes().join(u' '), videoSuffixes().join(u' '),
                          RosBag::fileSuffixes().join(u' '))});
        }
    }
    for (const QString &bag : std::as_const(bags)) {
        if (result.cancelled)
            break;
        const qsizetype before = result.problems.size();
        addBag(bag, result, progress);
        // Said by the name it was given, with where that leads.
        if (const QString given = givenAs.value(bag); !given.isEmpty())
            for (qsizetype i = before; i < result.problems.size(); ++i)
                if (result.problems[i].file == bag)
                    result.problems[i].file = QStringLiteral("%1 (a link to %2)").arg(given, bag);
    }
    const int count = std::max(1, m_options.shardCount);
    const int index = std::clamp(m_options.shardIndex, 1, count);
    const qsizetype begin = units.size() * (index - 1) / count;
    const qsizetype end = units.size() * index / count;
    for (qsizetype i = begin; i < end && !result.cancelled; ++i) {
        if (!units[i].video.isEmpty()) {
            addVideo(units[i].video, result, progress); // reports its own frames
            continue;
        }
        result.frames.append(units[i].still);
        const bool last = i + 1 == end;
        if (progress && ((i - begin) % 256 == 0 || last) &&
            !progress(int(i - begin + 1), int(end - begin), QString()))
            result.cancelled = !last;
    }
    return result;
}

void Importer::addFolder(const QString &root, ImportResult &result) const
{
    const QDir rootDir(root);
    QSet<QString> visited; // canonical paths, so a symlink loop is walked once
    QStringList pending{root};
    QStringList images;
    const QString skip =
        m_options.skipDir.isEmpty() ? QString() : QFileInfo(m_options.skipDir).canonicalFilePath();
    while (!pending.isEmpty()) {
        const QString dirPath = pending.takeFirst();
        const QString canonical = QFileInfo(dirPath).canonicalFilePath();
        if (canonical.isEmpty() || visited.contains(canonical) ||
            (!skip.isEmpty() && canonical == skip))
            continue;
        visited.insert(canonical);
        QDir dir(dirPath);
        for (const QString &name : undecodableNames(dirPath))
            result.problems.append({QStringLiteral("%1/%2").arg(dirPath, name), kNotUtf8});
        // A dataset MarkerLabel exported (perhaps into this very input folder): its images are
        // copies of frames, and importing them would add every frame twice.
        if (QFileInfo::exists(dir.filePath(QStringLiteral("markerlabel-manifest.json")))) {
            result.notes
                << QStringLiteral(
                       "%1: a MarkerLabel export (markerlabel-manifest.json); not imported again "
                       "(read a dataset with import-yolo)")
                       .arg(dirPath);
            continue;
        }
        if (!dir.isReadable()) {
            result.problems.append({dirPath, QStringLiteral("folder cannot be read")});
            continue;
        }
        const QFileInfoList entries =
            dir.entryInfoList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot | QDir::System);
        for (const QFileInfo &entry : entries) {
            if (RosBag::isBagPath(entry.absoluteFilePath())) {
                result.problems.append(
                    {entry.absoluteFilePath(),
                     QStringLiteral(
                         "ROS bag inside a folder is not imported; pass it on its own")});
            } else if (entry.isDir()) {
                pending.append(entry.absoluteFilePath());
            } else if (!entry.exists()) {
                result.problems.append(
                    {entry.absoluteFilePath(), QStringLiteral("broken symbolic link")});
            } else if (hasImageSuffix(entry.fileName()) && !entry.isFile()) {
                result.problems.append(
                    {entry.absoluteFilePath(),
                     QStringLiteral("not a regular file (a FIFO, device or socket); not read")});
            } else if (hasImageSuffix(entry.fileName())) {
                images.append(entry.absoluteFilePath());
            } else if (hasVideoSuffix(entry.fileName())) {
                result.problems.append(
                    {entry.absoluteFilePath(),
                     QStringLiteral("video inside a folder is not imported; pass it on its own")});
            } else {
                ++result.skippedFiles;
            }
        }
    }
    naturalSort(images);
    for (const QString &path : images)
        result.frames.append(stillFrame(QFileInfo(path), rootDir.relativeFilePath(path)));
}

void Importer::addBag(const QString &path, ImportResult &result, const Progress &progress) const
{
    BagImportOptions options;
    options.topics = m_options.bagTopicsByBag.value(path, m_options.bagTopics);
    options.every = m_options.every;
    options.startSeconds = m_options.bagStartSeconds;
    options.endSeconds = m_options.bagEndSeconds;
    options.shardIndex = m_options.shardIndex;
    options.shardCount = m_options.shardCount;
    options.framesDir = m_options.framesDir;
    options.knownSources = m_options.knownSources;
    BagImporter(options).import(path, result, progress);
}

// One folder per recording, named after the video and its content: the same video under any
// name (a copy, a link) finds the folder it had, a new recording saved under an old name gets
// its own. A video imported before its identity was recorded keeps its folder.
QString Importer::framesFolderFor(const QString &video, const QByteArray &identity) const
{
    for (const Source &known : m_options.knownSources)
        if (known.kind == SourceKind::Video && known.identity == identity)
            return known.framesFolder;
    for (const Source &known : m_options.knownSources)
        if (known.kind == SourceKind::Video && known.identity.isEmpty() && known.path == video)
            return known.framesFolder;
    return QDir(m_options.framesDir)
        .filePath(QStringLiteral("%1-%2").arg(fitToBytes(QFileInfo(video).fileName(), 100),
                                              QString::fromLatin1(identity.left(10))));
}

void Importer::addVideo(const QString &path, ImportResult &result, const Progress &progress) const
{
    QString problem;
    const std::optional<QByteArray> identity = recordingIdentity({path}, &problem);
    if (!identity) {
        result.problems.append({path, problem});
        return;
    }
    cv::VideoCapture capture;
    try {
        capture.open(path.toStdString());
    } catch (const cv::Exception &) {
    }
    if (!capture.isOpened()) {
        result.problems.append(
            {path, QStringLiteral("cannot open video (corrupt, or no decoder for it)")});
        return;
    }
    const QFileInfo info(path);
    const QString outDir = framesFolderFor(path, *identity);
    removeStaleTemporaries(outDir); // of a run killed while it wrote a frame
    if (!QDir().mkpath(outDir)) {
        result.problems.append(
            {path, QStringLiteral("cannot create %1 for its frames").arg(outDir)});
        return;
    }
    result.sources << Source{SourceKind::Video, path, *identity, outDir};
    QStringList earlierFolders; // of earlier recordings under this video's name
    for (const Source &known : m_options.knownSources)
        if (known.kind == SourceKind::Video && known.path == path && known.framesFolder != outDir)
            earlierFolders << known.framesFolder;
    const int total = int(capture.get(cv::CAP_PROP_FRAME_COUNT));
    const QString key = QStringLiteral("video:%1").arg(QString::fromLatin1(*identity));
    cv::Mat image;
    std::vector<uchar> encoded;
    for (int index = 0;; ++index) {
        bool more = false;
        try {
            more = capture.read(image);
        } catch (const cv::Exception &) {
        }
        if (!more)
            break;
        if (index % m_options.every != 0)
            continue;
        const QString name = QStringLiteral("frame_%1.jpg").arg(index, 6, 10, QChar(u'0'));
        // Encoded every time (the encoder gives the same bytes for the same frame): a file already
        // there is this frame only if its bytes are these (FrameWriter), never taken on trust.
        cv::imencode(".jpg", image, encoded, {cv::IMWRITE_JPEG_QUALITY, 95});
        FrameWriter::Frame frame;
        frame.file = QDir(outDir).filePath(name);
        frame.bytes =
            QByteArray(reinterpret_cast<const char *>(encoded.data()), qsizetype(encoded.size()));
        for (const QString &earlier : earlierFolders)
            frame.earlierAt << QDir(earlier).filePath(name);
        const FrameWriter::Written written = FrameWriter::writeOrFind(frame);
        if (!written.error.isEmpty()) {
            result.problems.append({path, written.error});
            return;
        }
        NewFrame f;
        f.absolutePath = written.file;
        f.displayName = QStringLiteral("%1/%2").arg(info.fileName(), name);
        f.groupKey = key;
        f.groupOrder = index;
        result.frames.append(f);
        if (progress && !progress(index + 1, total, info.fileName())) {
            result.cancelled = true;
            return;
        }
    }
    if (result.frames.isEmpty() || result.frames.last().groupKey != key)
        result.problems.append({path, QStringLiteral("video has no readable frames")});
}

} // namespace markerlabel
