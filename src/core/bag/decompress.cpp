#include "bag/decompress.h"

#include "files/regularfile.h"

#include <QDir>
#include <QFile>
#include <QStorageInfo>

#include <bzlib.h>
#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <memory>

#include <cerrno>
#include <cstdlib>

#include <fcntl.h>
#include <unistd.h>

namespace markerlabel::decompress {

namespace {
bool prepare(quint64 expectedSize, QByteArray &output, QString *error)
{
    if (expectedSize > kMaxBlockBytes) {
        *error = QStringLiteral("declares %1 bytes uncompressed, more than the %2 read at once")
                     .arg(expectedSize)
                     .arg(kMaxBlockBytes);
        return false;
    }
    output.resize(qsizetype(expectedSize));
    return true;
}
} // namespace

bool zstd(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error)
{
    // Writers put the size in the frame header: a damaged chunk is refused before allocating.
    const unsigned long long declared =
        ZSTD_getFrameContentSize(input.data(), size_t(input.size()));
    if (declared == ZSTD_CONTENTSIZE_ERROR) {
        *error = QStringLiteral("zstd: not a zstd frame");
        return false;
    }
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != expectedSize) {
        *error = QStringLiteral("zstd frame holds %1 bytes, %2 declared")
                     .arg(declared)
                     .arg(expectedSize);
        return false;
    }
    if (!prepare(expectedSize, output, error))
        return false;
    const size_t n =
        ZSTD_decompress(output.data(), size_t(output.size()), input.data(), size_t(input.size()));
    if (ZSTD_isError(n)) {
        *error = QStringLiteral("zstd: %1").arg(QString::fromLatin1(ZSTD_getErrorName(n)));
        return false;
    }
    if (n != expectedSize) {
        *error = QStringLiteral("zstd data gives %1 bytes, %2 declared").arg(n).arg(expectedSize);
        return false;
    }
    return true;
}

bool zstdFrame(QByteArrayView input, quint64 limit, QByteArray &output, QString *error)
{
    const unsigned long long size = ZSTD_getFrameContentSize(input.data(), size_t(input.size()));
    if (size != ZSTD_CONTENTSIZE_UNKNOWN && size != ZSTD_CONTENTSIZE_ERROR && size <= limit)
        return zstd(input, size, output, error);
    if (size == ZSTD_CONTENTSIZE_ERROR) {
        *error = QStringLiteral("not zstd data");
        return false;
    }
    // Size not in the frame header: stream it, growing the output.
    std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> stream(ZSTD_createDStream(),
                                                                      ZSTD_freeDStream);
    output.clear();
    ZSTD_inBuffer in{input.data(), size_t(input.size()), 0};
    QByteArray block(qsizetype(ZSTD_DStreamOutSize()), Qt::Uninitialized);
    size_t last = 1;
    while (in.pos < in.size) {
        ZSTD_outBuffer out{block.data(), size_t(block.size()), 0};
        last = ZSTD_decompressStream(stream.get(), &out, &in);
        if (ZSTD_isError(last)) {
            *error = QStringLiteral("zstd: %1").arg(QString::fromLatin1(ZSTD_getErrorName(last)));
            return false;
        }
        output.append(block.constData(), qsizetype(out.pos));
        if (quint64(output.size()) > limit) {
            *error = QStringLiteral("zstd data larger than %1 bytes").arg(limit);
            return false;
        }
    }
    if (last != 0) {
        *error = QStringLiteral("zstd data cut off");
        return false;
    }
    return true;
}

UnnamedFile::~UnnamedFile()
{
    if (m_fd >= 0)
        ::close(m_fd);
}

QString UnnamedFile::path() const
{
    return QStringLiteral("/proc/self/fd/%1").arg(m_fd);
}

namespace {
// O_TMPFILE: the file never has a name. Where the file system cannot (some network file
// systems), a named one, unlinked at once.
std::optional<UnnamedFile> makeUnnamedFile(QString *error)
{
    const QByteArray folder = QFile::encodeName(QDir::tempPath());
    int fd = ::open(folder.constData(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
    if (fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
        QByteArray pattern = folder + "/markerlabel-XXXXXX";
        fd = ::mkostemp(pattern.data(), O_CLOEXEC);
        if (fd >= 0)
            ::unlink(pattern.constData());
    }
    if (fd < 0) {
        *error = QStringLiteral("cannot make a temporary file in %1: %2")
                     .arg(QDir::tempPath(), systemErrorText(errno));
        return std::nullopt;
    }
    return UnnamedFile(fd);
}

bool writeAll(int fd, const char *data, size_t size)
{
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        data += n;
        size -= size_t(n);
    }
    return true;
}
} // namespace

std::optional<UnnamedFile> zstdToUnnamedFile(const QString &from, QString *error,
                                             const std::function<bool(qint64)> &keepGoing)
{
    QFile in;
    QString problem;
    if (!openRegularFile(from, in, &problem)) {
        *error = QStringLiteral("%1: %2").arg(from, problem);
        return std::nullopt;
    }
    std::optional<UnnamedFile> out = makeUnnamedFile(error);
    if (!out)
        return std::nullopt;
    const qint64 byRatio = kMaxFileRatio * in.size() + kFileRatioAllowance;
    const qint64 byDisk =
        std::max<qint64>(0, QStorageInfo(QDir::tempPath()).bytesAvailable() - kKeepFreeBytes);
    const qint64 limit = std::min({byRatio, kMaxFileBytes, byDisk});
    std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> stream(ZSTD_createDStream(),
                                                                      ZSTD_freeDStream);
    QByteArray inBlock(qsizetype(ZSTD_DStreamInSize()), Qt::Uninitialized);
    QByteArray outBlock(qsizetype(ZSTD_DStreamOutSize()), Qt::Uninitialized);
    size_t last = 0;
    qint64 read = 0;
    qint64 written = 0;
    while ((read = in.read(inBlock.data(), inBlock.size())) > 0) {
        if (keepGoing && !keepGoing(in.pos()))
            return std::nullopt;
        ZSTD_inBuffer input{inBlock.constData(), size_t(read), 0};
        while (input.pos < input.size) {
            ZSTD_outBuffer output{outBlock.data(), size_t(outBlock.size()), 0};
            last = ZSTD_decompressStream(stream.get(), &output, &input);
            if (ZSTD_isError(last)) {
                *error = QStringLiteral("%1 at byte %2: zstd: %3")
                             .arg(from)
                             .arg(in.pos())
                             .arg(QString::fromLatin1(ZSTD_getErrorName(last)));
                return std::nullopt;
            }
            written += qint64(output.pos);
            if (written > limit) {
                *error =
                    limit == byDisk
                        ? QStringLiteral("%1 unpacks to more than the %2 MB free in %3; not read")
                              .arg(from)
                              .arg(byDisk >> 20)
                              .arg(QDir::tempPath())
                        : QStringLiteral("%1 unpacks to more than %2 MB (%3 times its %4 bytes); "
                                         "not read: a damaged file, or a decompression bomb")
                              .arg(from)
                              .arg(limit >> 20)
                              .arg(kMaxFileRatio)
                              .arg(in.size());
                return std::nullopt;
            }
            if (!writeAll(out->descriptor(), outBlock.constData(), output.pos)) {
                *error = QStringLiteral("cannot unpack %1 into %2: %3")
                             .arg(from, QDir::tempPath(), systemErrorText(errno));
                return std::nullopt;
            }
        }
    }
    if (read < 0 || last != 0) {
        *error = QStringLiteral("%1: zstd data cut off at byte %2").arg(from).arg(in.pos());
        return std::nullopt;
    }
    return out;
}

bool lz4Frame(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error)
{
    // LZ4 cannot compress by more than 255:1, so a larger declared size is damage.
    if (expectedSize > 256 * quint64(input.size()) + 65536) {
        *error = QStringLiteral("lz4: %1 bytes cannot hold the %2 declared")
                     .arg(input.size())
                     .arg(expectedSize);
        return false;
    }
    if (!prepare(expectedSize, output, error))
        return false;
    LZ4F_dctx *raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
        *error = QStringLiteral("lz4: no decompression context");
        return false;
    }
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> context(
        raw, LZ4F_freeDecompressionContext);
    size_t inPos = 0;
    size_t outPos = 0;
    size_t hint = 1;
    while (inPos < size_t(input.size()) && hint != 0) {
        size_t inSize = size_t(input.size()) - inPos;
        size_t outSize = size_t(output.size()) - outPos;
        hint = LZ4F_decompress(context.get(), output.data() + outPos, &outSize,
                               input.data() + inPos, &inSize, nullptr);
        if (LZ4F_isError(hint)) {
            *error = QStringLiteral("lz4: %1").arg(QString::fromLatin1(LZ4F_getErrorName(hint)));
            return false;
        }
        if (inSize == 0 && outSize == 0)
            break; // no progress: the output is full or the input ends
        inPos += inSize;
        outPos += outSize;
    }
    if (hint != 0 || outPos != expectedSize) {
        *error = QStringLiteral("lz4 data gives %1 bytes, %2 declared%3")
                     .arg(outPos)
                     .arg(expectedSize)
                     .arg(hint != 0 ? QStringLiteral(" (frame cut off)") : QString());
        return false;
    }
    return true;
}

bool bzip2(QByteArrayView input, quint64 expectedSize, QByteArray &output, QString *error)
{
    if (!prepare(expectedSize, output, error))
        return false;
    unsigned int size = static_cast<unsigned int>(expectedSize);
    const int rc =
        BZ2_bzBuffToBuffDecompress(output.data(), &size, const_cast<char *>(input.data()),
                                   static_cast<unsigned int>(input.size()), 0, 0);
    if (rc != BZ_OK || size != expectedSize) {
        *error =
            rc == BZ_OK
                ? QStringLiteral("bz2 data gives %1 bytes, %2 declared").arg(size).arg(expectedSize)
                : QStringLiteral("bz2 data damaged (error %1)").arg(rc);
        return false;
    }
    return true;
}

quint32 crc32(QByteArrayView data)
{
    uLong crc = ::crc32(0L, Z_NULL, 0);
    const auto *bytes = reinterpret_cast<const Bytef *>(data.data());
    qsizetype left = data.size();
    while (left > 0) { // zlib takes uInt lengths
        const uInt n = uInt(std::min<qsizetype>(left, 1 << 30));
        crc = ::crc32(crc, bytes, n);
        bytes += n;
        left -= n;
    }
    return quint32(crc);
}

} // namespace markerlabel::decompress
