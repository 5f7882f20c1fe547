#include "media/framewriter.h"

#include "files/contenthash.h"
#include "files/regularfile.h"
#include "media/pngencoder.h"

#include <QFileInfo>
#include <QThread>
#include <QtConcurrent/QtConcurrentRun>

namespace markerlabel {

namespace {
// The file's bytes if it holds exactly `size` of them (else it is another frame anyway).
std::optional<QByteArray> existingBytes(const QString &file, qint64 size)
{
    const std::optional<FileIdentity> stat = statIdentity(file);
    if (!stat || stat->size != size)
        return stat ? std::optional<QByteArray>(QByteArray()) : std::nullopt;
    QString ignored;
    return readRegularFile(file, size, &ignored).value_or(QByteArray());
}

// "<stem>_c<16 hex digits of the content hash>.<ext>" beside `file`.
QString contentNamed(const QString &file, const QByteArray &bytes)
{
    const QFileInfo info(file);
    return QStringLiteral("%1/%2_c%3.%4")
        .arg(info.absolutePath(), info.completeBaseName(),
             QString::fromLatin1(contentHash(bytes).left(16)), info.suffix());
}
} // namespace

FrameWriter::FrameWriter()
{
    m_pool.setMaxThreadCount(std::max(1, QThread::idealThreadCount()));
}

FrameWriter::~FrameWriter()
{
    drain();
}

qint64 FrameWriter::sizeOf(const Frame &frame)
{
    return frame.bytes.size() + qint64(frame.pixels.total() * frame.pixels.elemSize());
}

void FrameWriter::submit(Frame frame, Done done)
{
    const qint64 bytes = sizeOf(frame);
    while (!m_pending.empty() && (m_inFlight + bytes > kBudgetBytes ||
                                  m_pending.size() >= size_t(2 * m_pool.maxThreadCount())))
        finishOldest();
    m_inFlight += bytes;
    m_pending.push_back({QtConcurrent::run(&m_pool, &FrameWriter::writeOrFind, std::move(frame)),
                         std::move(done), bytes});
}

void FrameWriter::drain()
{
    while (!m_pending.empty())
        finishOldest();
}

FrameWriter::Written FrameWriter::writeOrFind(const Frame &frame)
{
    QByteArray bytes = frame.bytes;
    if (!frame.pixels.empty()) {
        bytes = encodePngFast(frame.pixels);
        if (bytes.isEmpty())
            return {frame.file, QStringLiteral("cannot encode %1 as PNG").arg(frame.file)};
    }
    for (const QString &earlier : frame.earlierAt)
        if (existingBytes(earlier, bytes.size()).value_or(QByteArray()) == bytes)
            return {earlier, {}};
    QString target = frame.file;
    for (int attempt = 0; attempt < 2; ++attempt) {
        const std::optional<QByteArray> there = existingBytes(target, bytes.size());
        if (!there)
            break; // nothing there: write it
        if (*there == bytes)
            return {target, {}}; // this very frame, written before
        target = contentNamed(frame.file, bytes);
    }
    QString error;
    if (!makeFolders(QFileInfo(target).absolutePath(), &error) ||
        !writeFileWhole(target, bytes, &error))
        return {target, error};
    return {target, {}};
}

void FrameWriter::finishOldest()
{
    Pending pending = std::move(m_pending.front());
    m_pending.pop_front();
    m_inFlight -= pending.bytes;
    pending.done(pending.future.result());
}

} // namespace markerlabel
