#include "bagwriter.h"

#include "testsupport.h"

#include <QDir>
#include <QHash>
#include <QtEndian>

#include <zstd.h>

#include <memory>

namespace markerlabel::test {

namespace {
// CDR: little-endian, each value aligned to its size from the start of the payload (after the
// 4-byte encapsulation header).
class Cdr
{
public:
    Cdr() { m_bytes = QByteArray("\x00\x01\x00\x00", 4); }
    void align(int n)
    {
        while ((m_bytes.size() - 4) % n)
            m_bytes.append('\0');
    }
    void u8(quint8 v) { m_bytes.append(char(v)); }
    void u32(quint32 v)
    {
        align(4);
        const quint32 le = qToLittleEndian(v);
        m_bytes.append(reinterpret_cast<const char *>(&le), 4);
    }
    void string(const QString &text)
    {
        const QByteArray raw = text.toUtf8() + '\0';
        u32(quint32(raw.size()));
        m_bytes.append(raw);
    }
    void bytes(const QByteArray &data)
    {
        u32(quint32(data.size()));
        m_bytes.append(data);
    }
    void header(qint64 stampNs, const QString &frameId)
    {
        u32(quint32(stampNs / 1000000000));
        u32(quint32(stampNs % 1000000000));
        string(frameId);
    }
    QByteArray result() const { return m_bytes; }

private:
    QByteArray m_bytes;
};

// MCAP's little-endian primitives.
void le16(QByteArray &b, quint16 v)
{
    v = qToLittleEndian(v);
    b.append(reinterpret_cast<const char *>(&v), 2);
}
void le32(QByteArray &b, quint32 v)
{
    v = qToLittleEndian(v);
    b.append(reinterpret_cast<const char *>(&v), 4);
}
void le64(QByteArray &b, quint64 v)
{
    v = qToLittleEndian(v);
    b.append(reinterpret_cast<const char *>(&v), 8);
}
void text(QByteArray &b, const QString &s)
{
    const QByteArray raw = s.toUtf8();
    le32(b, quint32(raw.size()));
    b.append(raw);
}
QByteArray record(quint8 opcode, const QByteArray &content)
{
    QByteArray r(1, char(opcode));
    le64(r, quint64(content.size()));
    return r + content;
}

const QByteArray kMagic("\x89MCAP0\r\n", 8);

QByteArray header()
{
    QByteArray h;
    text(h, QStringLiteral("ros2"));
    text(h, QStringLiteral("markerlabel tests"));
    return record(0x01, h);
}

QByteArray schemaAndChannel(quint16 id, const QString &topic, const QString &type)
{
    QByteArray schema;
    le16(schema, id);
    text(schema, type);
    text(schema, QStringLiteral("ros2msg"));
    le32(schema, 0); // no definition carried: nothing to check it against
    QByteArray channel;
    le16(channel, id);
    le16(channel, id);
    text(channel, topic);
    text(channel, QStringLiteral("cdr"));
    le32(channel, 0); // no metadata
    return record(0x03, schema) + record(0x04, channel);
}

QByteArray footer()
{
    QByteArray dataEnd;
    le32(dataEnd, 0);
    QByteArray foot;
    le64(foot, 0);
    le64(foot, 0);
    le32(foot, 0);
    return record(0x0F, dataEnd) + record(0x02, foot) + kMagic;
}

QByteArray chunk(const QByteArray &records, bool zstd, quint64 declared)
{
    QByteArray stored = records;
    if (zstd) {
        stored.resize(qsizetype(ZSTD_compressBound(size_t(records.size()))));
        stored.resize(qsizetype(ZSTD_compress(stored.data(), size_t(stored.size()),
                                              records.constData(), size_t(records.size()), 3)));
    }
    QByteArray c;
    le64(c, 0);
    le64(c, 0);
    le64(c, declared);
    le32(c, 0); // no CRC
    text(c, zstd ? QStringLiteral("zstd") : QString());
    le64(c, quint64(stored.size()));
    c.append(stored);
    return record(0x06, c);
}
} // namespace

QByteArray cdrCompressedImage(qint64 stampNs, const QByteArray &data, const QString &format,
                              const QString &frameId)
{
    Cdr c;
    c.header(stampNs, frameId);
    c.string(format);
    c.bytes(data);
    return c.result();
}

QByteArray cdrRawImage(qint64 stampNs, quint32 width, quint32 height, const QString &encoding,
                       quint32 step, const QByteArray &data)
{
    Cdr c;
    c.header(stampNs, QStringLiteral("camera"));
    c.u32(height);
    c.u32(width);
    c.string(encoding);
    c.u8(0);
    c.u32(step);
    c.bytes(data);
    return c.result();
}

QByteArray mcapFile(const QList<BagMessage> &messages, McapChunks chunks)
{
    QByteArray body, pending;
    QHash<QString, quint16> channels;
    quint32 sequence = 0;
    auto flush = [&] {
        if (chunks == McapChunks::None)
            body += pending;
        else if (!pending.isEmpty())
            body += chunk(pending, chunks != McapChunks::Plain, quint64(pending.size()));
        pending.clear();
    };
    for (const BagMessage &m : messages) {
        if (!channels.contains(m.topic)) {
            const quint16 id = quint16(channels.size() + 1);
            channels.insert(m.topic, id);
            pending += schemaAndChannel(id, m.topic, m.type);
        }
        QByteArray message;
        le16(message, channels.value(m.topic));
        le32(message, sequence++);
        le64(message, quint64(m.logTimeNs));
        le64(message, quint64(m.logTimeNs));
        message.append(m.data);
        pending += record(0x05, message);
        if (chunks == McapChunks::ZstdEach)
            flush();
    }
    flush();
    return kMagic + header() + body + footer();
}

QByteArray mcapWithZeroChunk(const QString &topic, quint64 declaredSize)
{
    std::vector<char> zeros(size_t(declaredSize), '\0');
    QByteArray packed(qsizetype(ZSTD_compressBound(zeros.size())), Qt::Uninitialized);
    packed.resize(qsizetype(
        ZSTD_compress(packed.data(), size_t(packed.size()), zeros.data(), zeros.size(), 19)));
    QByteArray c;
    le64(c, 0);
    le64(c, 0);
    le64(c, declaredSize);
    le32(c, 0);
    text(c, QStringLiteral("zstd"));
    le64(c, quint64(packed.size()));
    c.append(packed);
    return kMagic + header() +
           schemaAndChannel(1, topic, QStringLiteral("sensor_msgs/msg/CompressedImage")) +
           record(0x06, c) + footer();
}

QByteArray zstdOfZeros(qint64 bytes)
{
    std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
    const QByteArray zeros(1 << 20, '\0');
    QByteArray packed, block(qsizetype(ZSTD_CStreamOutSize()), Qt::Uninitialized);
    for (qint64 done = 0; done < bytes; done += zeros.size()) {
        ZSTD_inBuffer in{zeros.constData(), size_t(std::min<qint64>(zeros.size(), bytes - done)),
                         0};
        while (in.pos < in.size) {
            ZSTD_outBuffer out{block.data(), size_t(block.size()), 0};
            ZSTD_compressStream2(cctx.get(), &out, &in, ZSTD_e_continue);
            packed.append(block.constData(), qsizetype(out.pos));
        }
    }
    for (size_t left = 1; left != 0;) {
        ZSTD_inBuffer in{nullptr, 0, 0};
        ZSTD_outBuffer out{block.data(), size_t(block.size()), 0};
        left = ZSTD_compressStream2(cctx.get(), &out, &in, ZSTD_e_end);
        packed.append(block.constData(), qsizetype(out.pos));
    }
    return packed;
}

void writeRosbag2Folder(const QString &folder, const QString &storageFile,
                        const QByteArray &storage, const QString &compressionMode)
{
    QDir().mkpath(folder);
    writeBytes(QDir(folder).filePath(storageFile), storage);
    const QByteArray yaml =
        QStringLiteral("rosbag2_bagfile_information:\n"
                       "  version: 5\n"
                       "  storage_identifier: mcap\n"
                       "  relative_file_paths:\n"
                       "    - %1\n"
                       "  compression_format: \"%2\"\n"
                       "  compression_mode: \"%3\"\n")
            .arg(storageFile, compressionMode.isEmpty() ? QString() : QStringLiteral("zstd"),
                 compressionMode)
            .toUtf8();
    writeBytes(QDir(folder).filePath(QStringLiteral("metadata.yaml")), yaml);
}

} // namespace markerlabel::test
