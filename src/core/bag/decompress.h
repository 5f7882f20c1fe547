#pragma once

#include <QByteArray>
#include <QByteArrayView>
#include <QString>

// The compressions bags use, over Debian's libraries: zstd (MCAP chunks, rosbag2 message and
// file compression), the LZ4 frame format (MCAP and ROS 1 chunks), bzip2 (ROS 1 chunks), and
// the CRC-32 MCAP checks chunks with.
namespace markerlabel::decompress {

// Each decompresses `input` into `output`, which must come out exactly `expectedSize` bytes
// (the size the container declares); false and `error` otherwise.
bool zstd(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error);
bool lz4Frame(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error);
bool bzip2(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error);
// A zstd frame whose size only the frame itself tells (rosbag2 message compression); at most
// `limit` bytes.
bool zstdFrame(QByteArrayView input, quint64 limit, QByteArray &output, QString *error);
// Streams a zstd-compressed file into another (rosbag2 file compression), memory bounded.
bool zstdFile(const QString &from, const QString &to, QString *error);

quint32 crc32(QByteArrayView data);

// Containers declare sizes; a damaged one may declare anything. Nothing larger is allocated.
constexpr quint64 kMaxBlockBytes = quint64(1) << 30;

} // namespace markerlabel::decompress
