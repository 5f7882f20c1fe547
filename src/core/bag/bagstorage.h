#pragma once

#include "bag/rosimage.h"

#include <QByteArrayView>
#include <QList>
#include <QString>

#include <functional>
#include <memory>
#include <optional>

class QIODevice;

namespace markerlabel {

// A topic as one storage file declares it (MCAP channel, rosbag2 topics row, ROS 1 connection).
struct BagConnection {
    QString topic;
    QString type;       // ROS type name, e.g. sensor_msgs/msg/Image
    QString definition; // the `.msg` text the bag carries for the type, empty if none
    RosSerialization serialization = RosSerialization::Cdr;
    bool serializationKnown = true; // false for e.g. an MCAP channel in JSON or protobuf
};

// One message, as stored. `data` is valid only during the visit.
struct BagRecord {
    int connection = -1; // index into BagStorageReader::connections()
    qint64 timestampNs = 0;
    QByteArrayView data;
    qint64 position = 0; // byte offset of its record (MCAP, ROS 1) or its messages.id (SQLite)
};

// Reads one storage file of a bag, streaming: records are visited in storage order and nothing
// larger than one chunk is held. A reader of a damaged file visits every complete record before
// the damage, then returns false with `error()` naming the position.
class BagStorageReader
{
public:
    using Visitor = std::function<bool(const BagRecord &)>; // false stops (no error)
    virtual ~BagStorageReader() = default;
    virtual bool read(const Visitor &visit) = 0;
    // Filled while reading: a file declares each connection before its first message.
    const QList<BagConnection> &connections() const { return m_connections; }
    QString error() const { return m_error; }
    // How far `read` has come, in bytes of the file, and the file's size (for progress).
    qint64 bytesRead() const { return m_bytesRead; }
    qint64 bytesTotal() const { return m_bytesTotal; }
    // The position reads and errors name: "byte N" or "message id N".
    virtual QString positionWord() const { return QStringLiteral("byte"); }

protected:
    bool fail(const QString &message)
    {
        m_error = message;
        return false;
    }
    QList<BagConnection> m_connections;
    QString m_error;
    qint64 m_bytesRead = 0;
    qint64 m_bytesTotal = 0;
};

// MCAP (https://mcap.dev/spec): a linear scan of the data section, chunks uncompressed, zstd or
// lz4, their CRC checked when set. Reads a file cut off by a crash up to its last whole record.
std::unique_ptr<BagStorageReader> makeMcapReader(std::unique_ptr<QIODevice> device);
// What an MCAP file's summary section says without reading its data: every channel and its
// message count, and the time span of all messages. Nothing for a file without a summary (one
// a crash cut off, or written without one).
struct McapSummary {
    QList<BagConnection> connections;
    QList<qint64> messageCounts; // per connection
    qint64 startNs = 0;
    qint64 endNs = 0;
};
std::optional<McapSummary> readMcapSummary(QIODevice &device);
// ROS 1 bag format 2.0: connections and message data, chunks none, bz2 or lz4.
std::unique_ptr<BagStorageReader> makeRos1Reader(std::unique_ptr<QIODevice> device);
// rosbag2 SQLite (.db3), schemas of Foxy, Humble and Iron+, opened read-only and immutable.
std::unique_ptr<BagStorageReader> makeSqliteReader(const QString &file);

} // namespace markerlabel
