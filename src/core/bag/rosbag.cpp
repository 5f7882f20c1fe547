#include "bag/rosbag.h"

#include "bag/decompress.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>
#include <QTemporaryDir>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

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

// rosbag2's metadata.yaml: the storage files in order, the storage and compression, the span.
struct Rosbag2Metadata {
    QStringList files;
    QString storage;
    QString compressionMode;
    QString compressionFormat;
    std::optional<qint64> startNs;
    std::optional<qint64> durationNs;
};

std::optional<Rosbag2Metadata> readMetadata(const QString &file, QString *error)
{
    try {
        const YAML::Node root = YAML::LoadFile(QFile::encodeName(file).toStdString());
        const YAML::Node info = root["rosbag2_bagfile_information"];
        if (!info.IsMap()) {
            *error = QStringLiteral("%1: no rosbag2_bagfile_information").arg(file);
            return std::nullopt;
        }
        Rosbag2Metadata m;
        for (const YAML::Node &path : info["relative_file_paths"])
            m.files << QString::fromStdString(path.as<std::string>());
        m.storage = QString::fromStdString(info["storage_identifier"].as<std::string>(""));
        m.compressionMode = QString::fromStdString(info["compression_mode"].as<std::string>(""));
        m.compressionFormat =
            QString::fromStdString(info["compression_format"].as<std::string>(""));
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
} // namespace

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
    bag.m_path = info.absoluteFilePath();
    if (info.isDir()) {
        const QString metadataFile = QDir(path).filePath(QStringLiteral("metadata.yaml"));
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
        for (const QString &file : metadata->files) {
            const QString absolute = QDir(path).absoluteFilePath(file);
            if (!QFileInfo::exists(absolute)) {
                *error = QStringLiteral("%1 lists %2, which is missing").arg(metadataFile, file);
                return std::nullopt;
            }
            bag.m_files << absolute;
        }
        if (bag.m_files.isEmpty()) {
            *error = QStringLiteral("%1 lists no storage files").arg(metadataFile);
            return std::nullopt;
        }
    } else if (!info.isFile()) {
        *error = QStringLiteral("%1: %2").arg(
            path, info.exists() ? QStringLiteral("not a file") : QStringLiteral("does not exist"));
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
    for (const QString &file : m_files) {
        if (!readFile(file, visit, done, total, progress, error))
            return false;
        done += QFileInfo(file).size();
    }
    return true;
}

bool RosBag::readFile(const QString &file, const Visitor &visit, qint64 doneBefore, qint64 total,
                      const Progress &progress, QString *error) const
{
    // rosbag2 file compression: the whole storage file is one zstd stream.
    QTemporaryDir plainDir;
    QString storageFile = file;
    if (file.endsWith(QLatin1String(".zstd"), Qt::CaseInsensitive)) {
        storageFile = plainDir.filePath(QFileInfo(file).completeBaseName());
        if (!plainDir.isValid() || !decompress::zstdFile(file, storageFile, error))
            return false;
    }
    std::unique_ptr<BagStorageReader> reader;
    if (m_storage == Storage::Sqlite) {
        reader = makeSqliteReader(storageFile);
    } else {
        auto device = std::make_unique<QFile>(storageFile);
        if (!device->open(QIODevice::ReadOnly)) {
            *error = QStringLiteral("%1: %2").arg(file, device->errorString());
            return false;
        }
        reader = m_storage == Storage::Mcap ? makeMcapReader(std::move(device))
                                            : makeRos1Reader(std::move(device));
    }
    QByteArray plain;
    QString problem;
    const QString fileName = QFileInfo(file).fileName();
    const QString positionWord = reader->positionWord();
    const bool ok = reader->read([&](const BagRecord &record) {
        QByteArrayView data = record.data;
        if (m_messageCompression) {
            if (!decompress::zstdFrame(data, decompress::kMaxBlockBytes, plain, &problem)) {
                problem = QStringLiteral("%1 at %2 %3: message data: %4")
                              .arg(file, reader->positionWord())
                              .arg(record.position)
                              .arg(problem);
                return false;
            }
            data = plain;
        }
        if (progress) // cheap: callers throttle what they do with it
            progress(doneBefore + reader->bytesRead(), total);
        return visit(Message{reader->connections().at(record.connection), record.timestampNs, data,
                             fileName, positionWord, record.position});
    });
    if (!problem.isEmpty()) {
        *error = problem;
        return false;
    }
    if (!ok) {
        *error = QStringLiteral("%1: %2").arg(file, reader->error());
        return false;
    }
    if (progress)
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
        return probe;
    }
    probe.encoding = image->format;
    if (compressedImageSuffix(*image).isEmpty()) {
        probe.problem =
            QStringLiteral("format '%1': its data is no JPEG, PNG or TIFF file").arg(image->format);
        return probe;
    }
    const cv::Mat raw(1, int(image->data.size()), CV_8U, const_cast<char *>(image->data.data()));
    const cv::Mat decoded = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
    probe.width = decoded.cols;
    probe.height = decoded.rows;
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
        QFile device(file);
        const std::optional<McapSummary> summary =
            file.endsWith(QLatin1String(".zstd"), Qt::CaseInsensitive) ||
                    !device.open(QIODevice::ReadOnly)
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
