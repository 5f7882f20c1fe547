#pragma once

#include "bag/bagstorage.h"

#include <QString>
#include <QStringList>

#include <functional>
#include <optional>

namespace markerlabel {

// What `bag-info` tells about one topic.
struct BagTopicInfo {
    QString name;
    QString type;
    qint64 messageCount = 0;
    qint64 firstNs = 0;
    qint64 lastNs = 0;
    std::optional<RosImageType> image; // set for sensor_msgs Image / CompressedImage
    QString encoding; // of the first message: Image encoding or CompressedImage format
    int width = 0;    // of the first message, 0 if unknown
    int height = 0;
    QString problem; // why its frames cannot be read (definition, serialization, first message)
};

// rosbag2's metadata.yaml: the storage files in order, the storage and compression, the span.
struct Rosbag2Metadata {
    QStringList files;
    QString storage;
    QString compressionMode;
    QString compressionFormat;
    std::optional<qint64> startNs;
    std::optional<qint64> durationNs;
};
// Parses metadata.yaml's text; `file` names it in errors (with the line).
std::optional<Rosbag2Metadata> parseRosbag2Metadata(const QByteArray &text, const QString &file,
                                                    QString *error);

// A bag's topics as the window lists them before an import.
struct BagListing {
    QString bagPath; // absolute
    QList<BagTopicInfo> topics;
    QString error; // the bag could not be opened or read to its end
    int imageTopicCount() const;
};

// A ROS bag as a user names it: a rosbag2 folder (metadata.yaml and one or several storage
// files, MCAP or SQLite, perhaps zstd-compressed per file or per message), a single .mcap or
// .db3 file, or a ROS 1 .bag file. Reads stream every storage file in order.
class RosBag
{
public:
    // Whether `path` names a bag (a folder with metadata.yaml, or a file ending .mcap, .db3 or
    // .bag, also with .zstd), without opening it.
    static bool isBagPath(const QString &path);
    static QStringList fileSuffixes(); // "mcap db3 bag"
    // Resolves the storage files; nothing and `error` for a folder whose metadata.yaml cannot be
    // read or lists files that are missing.
    static std::optional<RosBag> open(const QString &path, QString *error);

    // Canonical (links resolved, no trailing slash): `bag`, `bag/`, `./bag` and a link to it
    // are one path.
    QString path() const { return m_path; }
    QString name() const; // the folder's or file's name, suffix dropped
    // What tells this recording from another by content (recordingIdentity of its files): a
    // copy has the same, a new recording saved under the same name another.
    std::optional<QByteArray> identity(QString *error) const;
    QStringList files() const { return m_files; }
    QString formatName() const; // "rosbag2 MCAP", "rosbag2 SQLite", "ROS 1 bag 2.0"
    // From metadata.yaml, when the bag has one.
    std::optional<qint64> startNs() const { return m_startNs; }
    std::optional<qint64> durationNs() const { return m_durationNs; }

    struct Message {
        const BagConnection &connection;
        qint64 timestampNs;
        QByteArrayView data;         // the serialized message, decompressed; valid during the visit
        const QString &fileName;     // of its storage file
        const QString &positionWord; // "byte" or "message id"
        qint64 position;
        // "<file> at byte N", made only when a message must be named (not for every message).
        QString where() const
        {
            return QStringLiteral("%1 at %2 %3").arg(fileName, positionWord).arg(position);
        }
    };
    using Visitor = std::function<bool(const Message &)>; // false stops
    // Also called while a compressed storage file is unpacked; false stops.
    using Progress = std::function<bool(qint64 bytesDone, qint64 bytesTotal)>;
    // Reads every message of every storage file. False and `error` (naming the file and the
    // position) on damage; every message before it was visited. Stopped by the visitor or the
    // progress, it returns true.
    bool read(const Visitor &visit, QString *error, const Progress &progress = {}) const;
    // Every topic with counts, time span and, for image topics, the first message's encoding
    // and size. Reads the whole bag.
    QList<BagTopicInfo> topics(QString *error) const;
    // open + topics. `quick`: an MCAP bag whose files all have a summary is listed from it,
    // reading messages only until every image topic has shown one (counts exact, each topic's
    // time span the whole bag's); the window's topic choice uses it.
    static BagListing list(const QString &path, bool quick = false);

private:
    std::optional<QList<BagTopicInfo>> topicsFromSummaries(QString *error) const;
    bool readFile(const QString &file, const Visitor &visit, qint64 doneBefore, qint64 total,
                  const Progress &progress, QString *error, bool &stopped) const;
    QString m_path;
    QStringList m_files;
    enum class Storage { Mcap, Sqlite, Ros1 } m_storage = Storage::Mcap;
    bool m_messageCompression = false; // rosbag2 compression_mode: message (zstd)
    std::optional<qint64> m_startNs;
    std::optional<qint64> m_durationNs;
};

// The first message's encoding and size, or why it cannot be decoded (bag-info, the importer).
struct ImageProbe {
    QString encoding;
    int width = 0;
    int height = 0;
    QString problem;
};
ImageProbe probeImage(const BagConnection &connection, QByteArrayView data);
// Why an image topic's messages cannot be read at all (its serialization, or a carried message
// definition other than the fields decoded); empty when they can.
QString imageTopicRefusal(const BagConnection &connection, RosImageType type);

} // namespace markerlabel
