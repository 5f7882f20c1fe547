#pragma once

// Writes small ROS bags for tests that need what the ecosystem's bags in ../shared/rosbags do
// not hold: chosen record times (repeated, out of order), hostile headers and sizes. Formats as
// ../shared/rosbags/FORMATS.md gives them; never used by the product.

#include <QByteArray>
#include <QList>
#include <QString>

namespace markerlabel::test {

// Serialized ROS 2 messages (CDR, little-endian).
QByteArray cdrCompressedImage(qint64 stampNs, const QByteArray &data,
                              const QString &format = QStringLiteral("jpeg"),
                              const QString &frameId = QStringLiteral("camera"));
QByteArray cdrRawImage(qint64 stampNs, quint32 width, quint32 height, const QString &encoding,
                       quint32 step, const QByteArray &data);

struct BagMessage {
    QString topic;
    QString type; // e.g. sensor_msgs/msg/CompressedImage
    qint64 logTimeNs = 0;
    QByteArray data;
};

enum class McapChunks { None, Plain, Zstd, ZstdEach };
// An MCAP file of these messages in this order (no summary section): top-level records
// (None), one chunk holding them all, uncompressed or zstd-compressed, or a zstd chunk each.
QByteArray mcapFile(const QList<BagMessage> &messages, McapChunks chunks = McapChunks::None);
// A zstd chunk that declares `declaredSize` uncompressed bytes of zeros and holds them (a bomb
// of that ratio), after a channel of `topic`.
QByteArray mcapWithZeroChunk(const QString &topic, quint64 declaredSize);

// `bytes` zeros as one zstd stream, compressed block by block (a decompression bomb of any size,
// made in little memory).
QByteArray zstdOfZeros(qint64 bytes);

// A rosbag2 folder: metadata.yaml naming `storageFile` (written beside it), MCAP storage.
void writeRosbag2Folder(const QString &folder, const QString &storageFile,
                        const QByteArray &storage, const QString &compressionMode = {});

} // namespace markerlabel::test
