#pragma once

#include <QByteArray>
#include <QByteArrayView>
#include <QString>

#include <functional>
#include <optional>
#include <utility>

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
// A temporary file without a name (O_TMPFILE), so it is gone whatever ends the process. Readers
// open it again through path() (/proc/self/fd/N).
class UnnamedFile
{
public:
    explicit UnnamedFile(int fd)
        : m_fd(fd)
    {}
    UnnamedFile(UnnamedFile &&other) noexcept
        : m_fd(std::exchange(other.m_fd, -1))
    {}
    UnnamedFile(const UnnamedFile &) = delete;
    UnnamedFile &operator=(const UnnamedFile &) = delete;
    UnnamedFile &operator=(UnnamedFile &&other) noexcept
    {
        std::swap(m_fd, other.m_fd);
        return *this;
    }
    ~UnnamedFile();
    int descriptor() const { return m_fd; }
    QString path() const;

private:
    int m_fd = -1;
};

// What a compressed storage file may unpack to: a bomb (30000:1 zeros) is refused before it
// fills the disk. Real bags of camera images compress by far less.
constexpr qint64 kMaxFileRatio = 1000;
constexpr qint64 kFileRatioAllowance = 64LL << 20; // small files may unpack to this much whatever
constexpr qint64 kMaxFileBytes = 64LL << 30;
constexpr qint64 kKeepFreeBytes = 256LL << 20; // left free on the temporary folder's disk

// Streams a zstd-compressed file (rosbag2 file compression) into an UnnamedFile in the temporary
// folder, memory bounded, within the limits above. `keepGoing(compressed bytes read)` is asked
// between blocks; false stops (nothing, and no error).
std::optional<UnnamedFile> zstdToUnnamedFile(const QString &from, QString *error,
                                             const std::function<bool(qint64)> &keepGoing);

quint32 crc32(QByteArrayView data);

// Containers declare sizes; a damaged one may declare anything. Nothing larger is allocated:
// a chunk or message of camera frames is far smaller (a 64 MP RGB image is 192 MiB), and a
// hostile bag's chunk that claims gigabytes costs no more than this.
constexpr quint64 kMaxBlockBytes = quint64(192) << 20;

} // namespace markerlabel::decompress
