#include "bag/rosbag.h"

#include "bag/decompress.h"
#include "files/contenthash.h"
#include "files/regularfile.h"
#include "media/imageheader.h"
#include "media/imageio.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>

#include <yaml-cpp/yaml.h>

namespace markerlabel {

namespace {
QString storageSuffixOf(const QString &file) // "mcap", "db3", "bag" (a .zstd dropped)
{
    QString name = QFileInfo(file).fileName().toLower();
    if (name.endsWith(QLatin1String(".zstd")))
        name.chop(5);
    return name.section(u'.', -1);
}

std::optional<Rosbag2Metadata> readMetadata(const QString &file, QString *error)
{
    // Read through the regular-file check first: YAML::LoadFile would wait forever on a FIFO.
    constexpr qint64 kMaxMetadataBytes = 16 << 20;
    QString problem;
    const std::optional<QByteArray> text = readRegularFile(file, kMaxMetadataBytes, &problem);
    if (!text) {
        *error = QStringLiteral("%1: %2").arg(file, problem);
        return std::nullopt;
    }
    return parseRosbag2Metadata(*text, file, error);
}
} // namespace

std::optional<Rosbag2Metadata> parseRosbag2Metadata(const QByteArray &text, const QString &file,
                                                    QString *error)
{
    try {
        const YAML::Node root = YAML::Load(text.toStdString());
        const YAML::Node info = root["rosbag2_bagfile_information"];
        if (!info.IsMap()) {
            *error = QStringLiteral("%1: no rosbag2_bagfile_information").arg(file);
            return std::nullopt;
        }
        // A key left empty ("compression_format:") is YAML's null: read as no text.
        auto textOf = [](const YAML::Node &node) {
            return node && node.IsScalar() ? QString::fromStdString(node.as<std::string>())
                                           : QString();
        };
        Rosbag2Metadata m;
        for (const YAML::Node &path : info["relative_file_paths"])
            m.files << QString::fromStdString(path.as<std::string>());
        m.storage = textOf(info["storage_identifier"]);
        m.compressionMode = textOf(info["compression_mode"]);
        m.compressionFormat = textOf(info["compression_format"]);
        if (const YAML::Node start = info["starting_time"];
            start && start.IsMap() && start["nanoseconds_since_epoch"])
            m.startNs = start["nanoseconds_since_epoch"].as<qint64>();
        if (const YAML::Node duration = info["duration"];
            duration && duration.IsMap() && duration["nanoseconds"])
            m.durationNs = duration["nanoseconds"].as<qint64>();
        return m;
    } catch (const YAML::Exception &e) {
        *error = QStringLiteral("%1:%2: %3")
                     .arg(file)
                     .arg(e.mark.line + 1)
                     .arg(QString::fromStdString(e.msg));
        return std::nullopt;
    }
}

QStringList RosBag::fileSuffixes()
{
    return {QStringLiteral("mcap"), QStringLiteral("db3"), QStringLiteral("bag")};
}

bool RosBag::isBagPath(const QString &path)
{
    const QFileInfo info(path);
    if (info.isDir())
        return QFileInfo::exists(QDir(path).filePath(QStringLiteral("metadata.yaml")));
    return fileSuffixes().contains(storageSuffixOf(path));
}

std::optional<RosBag> RosBag::open(const QString &path, QString *error)
{
    const QFileInfo info(path);
    RosBag bag;
    // One spelling per bag: a trailing slash, "./" or a link would otherwise name a second bag.
    bag.m_path = info.exists() ? info.canonicalFilePath() : info.absoluteFilePath();
    if (info.isDir()) {
        const QString metadataFile = QDir(bag.m_path).filePath(QStringLiteral("metadata.yaml"));
        const std::optional<Rosbag2Metadata> metadata = readMetadata(metadataFile, error);
        if (!metadata)
            return std::nullopt;
        if (metadata->compressionMode.toLower() != u"" &&
            metadata->compressionFormat.toLower() != u"zstd") {
            *error = QStringLiteral("%1: compression '%2' is not supported (zstd is)")
                         .arg(metadataFile, metadata->compressionFormat);
            return std::nullopt;
        }
        bag.m_messageCompression = metadata->compressionMode.toLower() == u"message";
        bag.m_startNs = metadata->startNs;
        bag.m_durationNs = metadata->durationNs;
        const QDir folder(bag.m_path);
        for (const QString &file : metadata->files) {
            // By its real path: a link out of the folder is outside it, and a file listed twice
            // (under two spellings) would be read twice.
            const QFileInfo listed(folder.absoluteFilePath(file));
            const QString absolute =
                listed.exists() ? listed.canonicalFilePath() : QDir::cleanPath(listed.filePath());
            if (!absolute.startsWith(bag.m_path + u'/')) {
                *error = QStringLiteral("%1 lists %2, which is outside the bag's folder; not read")
                             .arg(metadataFile, file);
                return std::nullopt;
            }
            if (bag.m_files.contains(absolute)) {
                *error = QStringLiteral("%1 lists %2 twice; not read").arg(metadataFile, file);
                return std::nullopt;
            }
            const QString reason = notRegularFileReason(absolute);
            if (!reason.isEmpty()) {
                *error =
                    QStringLiteral("%1 lists %2, which %3")
                        .arg(metadataFile, file,
                             reason == u"does not exist" ? QStringLiteral("is missing") : reason);
                return std::nullopt;
            }
            bag.m_files << absolute;
        }
        if (bag.m_files.isEmpty()) {
            *error = QStringLiteral("%1 lists no storage files").arg(metadataFile);
            return std::nullopt;
        }
    } else if (const QString reason = notRegularFileReason(path); !reason.isEmpty()) {
        *error = QStringLiteral("%1: %2").arg(path, reason);
        return std::nullopt;
    } else {
        bag.m_files << bag.m_path;
    }
    const QString suffix = storageSuffixOf(bag.m_files.first());
    if (!fileSuffixes().contains(suffix)) {
        *error = QStringLiteral("%1: storage '.%2' is not one of MCAP, SQLite (.db3) or ROS 1")
                     .arg(bag.m_files.first(), suffix);
        return std::nullopt;
    }
    bag.m_storage = suffix == u"mcap"  ? Storage::Mcap
                    : suffix == u"db3" ? Storage::Sqlite
                                       : Storage::Ros1;
    return bag;
}

std::optional<QByteArray> RosBag::identity(QString *error) const
{
    QString problem;
    std::optional<QByteArray> id = recordingIdentity(m_files, &problem);
    if (!id)
        *error = QStringLiteral("%1: %2").arg(m_files.value(0, m_path), problem);
    return id;
}

QString RosBag::name() const
{
    const QFileInfo info(m_path);
    if (info.isDir())
        return info.fileName();
    QString name = info.fileName();
    if (name.endsWith(QLatin1String(".zstd"), Qt::CaseInsensitive))
        name.chop(5);
    return name.section(u'.', 0, -2);
}

QString RosBag::formatName() const
{
    switch (m_storage) {
    case Storage::Mcap:
        return QStringLiteral("rosbag2 MCAP");
    case Storage::Sqlite:
        return QStringLiteral("rosbag2 SQLite");
    case Storage::Ros1:
        return QStringLiteral("ROS 1 bag");
    }
    return {};
}

bool RosBag::read(const Visitor &visit, QString *error, const Progress &progress) const
{
    qint64 total = 0;
    for (const QString &file : m_files)
        total += QFileInfo(file).size();
    qint64 done = 0;
    bool stopped = false;
    for (const QString &file : m_files) {
        if (!readFile(file, visit, done, total, progress, error, stopped))
            return false;
        if (stopped)
            break;
        done += QFileInfo(file).size();
    }
    return true;
}

bool RosBag::readFile(const QString &file, const Visitor &visit, qint64 doneBefore, qint64 total,
                      const Progress &progress, QString *error, bool &stopped) const
{
    // rosbag2 file compression: the whole storage file is one zstd stream, unpacked into a
    // temporary file that has no name from the start (no exit, kill -9 included, leaves it).
    std::optional<decompress::UnnamedFile> plain;
    QString storageFile = file;
    if (file.endsWith(QLatin1String(".zstd"), Qt::CaseInsensitive)) {
        plain = decompress::zstdToUnnamedFile(file, error, [&](qint64 compressedBytesRead) {
            stopped = progress && !progress(doneBefore + compressedBytesRead, total);
            return !stopped;
        });
        if (stopped)
            return true;
        if (!plain)
            return false;
        storageFile = plain->path();
    }
    std::unique_ptr<BagStorageReader> reader;
    if (m_storage == Storage::Sqlite) {
        reader = makeSqliteReader(storageFile);
    } else {
        auto device = std::make_unique<QFile>();
        QString problem;
        if (!openRegularFile(storageFile, *device, &problem)) {
            *error = QStringLiteral("%1: %2").arg(file, problem);
            return false;
        }
        reader = m_storage == Storage::Mcap ? makeMcapReader(std::move(device))
                                            : makeRos1Reader(std::move(device));
    }
    QByteArray plainMessage;
    QString problem;
    const QString fileName = QFileInfo(file).fileName();
    const QString positionWord = reader->positionWord();
    const bool ok = reader->read([&](const BagRecord &record) {
        QByteArrayView data = record.data;
        if (m_messageCompression) {
            if (!decompress::zstdFrame(data, decompress::kMaxBlockBytes, plainMessage, &problem)) {
                problem = QStringLiteral("%1 at %2 %3: message data: %4")
                              .arg(file, reader->positionWord())
                              .arg(record.position)
                              .arg(problem);
                return false;
            }
            data = plainMessage;
        }
        // Cheap: callers throttle what they do with it.
        if (progress && !progress(doneBefore + reader->bytesRead(), total)) {
            stopped = true;
            return false;
        }
        stopped = !visit(Message{reader->connections().at(record.connection), record.timestampNs,
                                 data, fileName, positionWord, record.position});
        return !stopped;
    });
    if (!problem.isEmpty()) {
        *error = problem;
        return false;
    }
    if (!ok) {
        *error = QStringLiteral("%1: %2").arg(file, reader->error());
        return false;
    }
    if (progress && !stopped)
        progress(doneBefore + QFileInfo(file).size(), total);
    return true;
}

QString imageTopicRefusal(const BagConnection &connection, RosImageType type)
{
    if (!connection.serializationKnown)
        return QStringLiteral("its messages are not in CDR or ROS 1 serialization");
    return checkImageDefinition(connection.definition, type, connection.serialization);
}

namespace {
// Frames over the importer's pixel limit are refused one by one; bag-info says so up front.
QString overTheLimit(const ImageProbe &probe)
{
    const qint64 pixels = qint64(probe.width) * probe.height;
    if (pixels <= kMaxImagePixels)
        return {};
    return QStringLiteral("its frames are %1x%2 (%3 MP), over the %4 MP limit")
        .arg(probe.width)
        .arg(probe.height)
        .arg(pixels / 1'000'000)
        .arg(kMaxImagePixels / 1'000'000);
}

void takeProbe(BagTopicInfo &info, const ImageProbe &probe)
{
    info.encoding = probe.encoding;
    info.width = probe.width;
    info.height = probe.height;
    info.problem = probe.problem;
}
} // namespace

ImageProbe probeImage(const BagConnection &connection, QByteArrayView data)
{
    ImageProbe probe;
    const std::optional<RosImageType> type = rosImageTypeOf(connection.type);
    if (!type)
        return probe;
    probe.problem = imageTopicRefusal(connection, *type);
    if (!probe.problem.isEmpty())
        return probe;
    const std::optional<RosImageMessage> image =
        decodeRosImage(data, *type, connection.serialization, &probe.problem);
    if (!image)
        return probe;
    if (*type == RosImageType::Raw) {
        probe.encoding = image->encoding;
        probe.width = int(image->width);
        probe.height = int(image->height);
        probe.problem = overTheLimit(probe);
        return probe;
    }
    probe.encoding = image->format;
    if (compressedImageSuffix(*image).isEmpty()) {
        probe.problem =
            QStringLiteral("format '%1': its data is no JPEG, PNG or TIFF file").arg(image->format);
        return probe;
    }
    // The header tells the size: nothing is decoded (a header claiming 30000x30000 costs nothing).
    const ImageHeaderInfo header = readImageHeader(image->data);
    if (!header.ok()) {
        probe.problem = header.error;
        return probe;
    }
    probe.width = header.size.width();
    probe.height = header.size.height();
    probe.problem = overTheLimit(probe);
    return probe;
}

QList<BagTopicInfo> RosBag::topics(QString *error) const
{
    QList<BagTopicInfo> topics;
    QHash<QString, qsizetype> index;
    read(
        [&](const Message &m) {
            auto it = index.find(m.connection.topic);
            if (it == index.end()) {
                BagTopicInfo info;
                info.name = m.connection.topic;
                info.type = m.connection.type;
                info.image = rosImageTypeOf(info.type);
                info.firstNs = info.lastNs = m.timestampNs;
                takeProbe(info, probeImage(m.connection, m.data));
                it = index.insert(info.name, topics.size());
                topics.append(info);
            }
            BagTopicInfo &info = topics[*it];
            ++info.messageCount;
            info.firstNs = std::min(info.firstNs, m.timestampNs);
            info.lastNs = std::max(info.lastNs, m.timestampNs);
            return true;
        },
        error);
    return topics;
}

int BagListing::imageTopicCount() const
{
    return int(std::count_if(topics.cbegin(), topics.cend(),
                             [](const BagTopicInfo &t) { return t.image.has_value(); }));
}

BagListing RosBag::list(const QString &path, bool quick)
{
    BagListing listing;
    listing.bagPath = QFileInfo(path).absoluteFilePath();
    const std::optional<RosBag> bag = open(path, &listing.error);
    if (!bag)
        return listing;
    const std::optional<QList<BagTopicInfo>> fast =
        quick ? bag->topicsFromSummaries(&listing.error) : std::nullopt;
    listing.topics = fast ? *fast : bag->topics(&listing.error);
    return listing;
}

std::optional<QList<BagTopicInfo>> RosBag::topicsFromSummaries(QString *error) const
{
    if (m_storage != Storage::Mcap || m_messageCompression)
        return std::nullopt;
    QList<BagTopicInfo> topics;
    QHash<QString, qsizetype> index;
    for (const QString &file : m_files) {
        QFile device;
        QString problem;
        const std::optional<McapSummary> summary =
            file.endsWith(QLatin1String(".zstd"), Qt::CaseInsensitive) ||
                    !openRegularFile(file, device, &problem)
                ? std::nullopt
                : readMcapSummary(device);
        if (!summary)
            return std::nullopt;
        for (qsizetype i = 0; i < summary->connections.size(); ++i) {
            const BagConnection &c = summary->connections[i];
            auto it = index.find(c.topic);
            if (it == index.end()) {
                BagTopicInfo info;
                info.name = c.topic;
                info.type = c.type;
                info.image = rosImageTypeOf(c.type);
                info.firstNs = summary->startNs;
                info.lastNs = summary->endNs;
                it = index.insert(c.topic, topics.size());
                topics << info;
            }
            BagTopicInfo &info = topics[*it];
            info.messageCount += summary->messageCounts.value(i);
            info.firstNs = std::min(info.firstNs, summary->startNs);
            info.lastNs = std::max(info.lastNs, summary->endNs);
        }
    }
    // The first message of each image topic tells its encoding and size.
    qsizetype unprobed = std::count_if(topics.cbegin(), topics.cend(), [](const BagTopicInfo &t) {
        return t.image && t.messageCount > 0;
    });
    QSet<QString> probed;
    if (unprobed > 0)
        read(
            [&](const Message &m) {
                const auto it = index.constFind(m.connection.topic);
                if (it == index.cend() || !topics[*it].image || probed.contains(m.connection.topic))
                    return true;
                takeProbe(topics[*it], probeImage(m.connection, m.data));
                probed.insert(m.connection.topic);
                return --unprobed > 0;
            },
            error);
    return topics;
}

} // namespace markerlabel
