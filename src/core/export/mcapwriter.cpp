#include "export/mcapwriter.h"

#include <QIODevice>
#include <QtEndian>

#include <zlib.h>
#include <zstd.h>

#include <algorithm>

namespace markerlabel {

namespace {
const QByteArray kMagic("\x89MCAP0\r\n", 8);
enum Opcode : quint8 {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kMessageIndex = 0x07,
    kChunkIndex = 0x08,
    kStatistics = 0x0B,
    kSummaryOffset = 0x0E,
    kDataEnd = 0x0F,
};

// MCAP's little-endian primitives, appended to a record's content.
class Content
{
public:
    Content &u8(quint8 v) { return raw(&v, 1); }
    Content &u16(quint16 v) { return le(v); }
    Content &u32(quint32 v) { return le(v); }
    Content &u64(quint64 v) { return le(v); }
    Content &text(const QString &s) { return bytes32(s.toUtf8()); }
    Content &bytes32(const QByteArray &b)
    {
        u32(quint32(b.size()));
        m_b += b;
        return *this;
    }
    Content &append(const QByteArray &b)
    {
        m_b += b;
        return *this;
    }
    const QByteArray &data() const { return m_b; }
    QByteArray record(quint8 opcode) const
    {
        Content r;
        r.u8(opcode).u64(quint64(m_b.size()));
        return r.m_b + m_b;
    }

private:
    template<typename T> Content &le(T v)
    {
        v = qToLittleEndian(v);
        return raw(&v, sizeof v);
    }
    Content &raw(const void *p, qsizetype n)
    {
        m_b.append(static_cast<const char *>(p), n);
        return *this;
    }
    QByteArray m_b;
};

quint32 crcOf(quint32 crc, const QByteArray &bytes)
{
    return quint32(::crc32(uLong(crc), reinterpret_cast<const Bytef *>(bytes.constData()),
                           uInt(bytes.size())));
}
} // namespace

McapWriter::McapWriter(QIODevice &out, const QString &library)
    : m_out(out)
{
    write(kMagic);
    write(Content().text(QString()).text(library).record(kHeader));
}

void McapWriter::write(const QByteArray &bytes)
{
    if (m_failed)
        return;
    if (m_out.write(bytes) != bytes.size())
        m_failed = true;
    m_dataCrc = crcOf(m_dataCrc, bytes);
    m_position += quint64(bytes.size());
}

quint16 McapWriter::addSchema(const QString &name, const QString &encoding, const QByteArray &data)
{
    const quint16 id = ++m_schemas;
    const QByteArray record =
        Content().u16(id).text(name).text(encoding).bytes32(data).record(kSchema);
    m_schemaRecords += record;
    write(record);
    return id;
}

quint16 McapWriter::addChannel(quint16 schemaId, const QString &topic,
                               const QString &messageEncoding,
                               const QMap<QString, QString> &metadata)
{
    const quint16 id = ++m_channels;
    Content map;
    for (auto it = metadata.cbegin(); it != metadata.cend(); ++it)
        map.text(it.key()).text(it.value());
    const QByteArray record = Content()
                                  .u16(id)
                                  .u16(schemaId)
                                  .text(topic)
                                  .text(messageEncoding)
                                  .bytes32(map.data())
                                  .record(kChannel);
    m_channelRecords += record;
    write(record);
    return id;
}

void McapWriter::addMessage(quint16 channelId, qint64 logTimeNs, qint64 publishTimeNs,
                            const QByteArray &data)
{
    if (m_chunk.isEmpty()) {
        m_chunkStart = m_chunkEnd = logTimeNs;
    }
    m_chunkStart = std::min(m_chunkStart, logTimeNs);
    m_chunkEnd = std::max(m_chunkEnd, logTimeNs);
    m_start = m_messages == 0 ? logTimeNs : std::min(m_start, logTimeNs);
    m_end = m_messages == 0 ? logTimeNs : std::max(m_end, logTimeNs);
    m_chunkIndex[channelId].append({quint64(logTimeNs), quint64(m_chunk.size())});
    m_chunk += Content()
                   .u16(channelId)
                   .u32(++m_sequence)
                   .u64(quint64(logTimeNs))
                   .u64(quint64(publishTimeNs))
                   .append(data)
                   .record(kMessage);
    ++m_messages;
    ++m_messageCounts[channelId];
    if (m_chunk.size() >= kChunkBytes)
        flushChunk();
}

void McapWriter::flushChunk()
{
    if (m_chunk.isEmpty())
        return;
    QByteArray packed(qsizetype(ZSTD_compressBound(size_t(m_chunk.size()))), Qt::Uninitialized);
    const size_t n = ZSTD_compress(packed.data(), size_t(packed.size()), m_chunk.constData(),
                                   size_t(m_chunk.size()), 3);
    const bool compressed = !ZSTD_isError(n) && qsizetype(n) < m_chunk.size();
    packed = compressed ? packed.left(qsizetype(n)) : m_chunk;
    ChunkIndex index;
    index.start = m_chunkStart;
    index.end = m_chunkEnd;
    index.offset = m_position;
    index.compressedSize = quint64(packed.size());
    index.uncompressedSize = quint64(m_chunk.size());
    const QByteArray chunk = Content()
                                 .u64(quint64(m_chunkStart))
                                 .u64(quint64(m_chunkEnd))
                                 .u64(quint64(m_chunk.size()))
                                 .u32(crcOf(0, m_chunk))
                                 .text(compressed ? QStringLiteral("zstd") : QString())
                                 .u64(quint64(packed.size()))
                                 .append(packed)
                                 .record(kChunk);
    write(chunk);
    index.length = quint64(chunk.size());
    const quint64 indexesStart = m_position;
    for (auto it = m_chunkIndex.cbegin(); it != m_chunkIndex.cend(); ++it) {
        index.messageIndexOffsets.insert(it.key(), m_position);
        Content entries;
        for (const auto &[time, offset] : it.value())
            entries.u64(time).u64(offset);
        write(Content().u16(it.key()).bytes32(entries.data()).record(kMessageIndex));
    }
    index.messageIndexLength = m_position - indexesStart;
    m_chunkIndexes << index;
    m_chunk.clear();
    m_chunkIndex.clear();
}

bool McapWriter::finish()
{
    flushChunk();
    write(Content().u32(m_dataCrc).record(kDataEnd));
    // The summary: its groups in order, each remembered for the summary offsets.
    struct Group {
        quint8 opcode;
        quint64 start, length;
    };
    QList<Group> groups;
    const quint64 summaryStart = m_position;
    quint32 summaryCrc = 0;
    auto summaryWrite = [&](quint8 opcode, const QByteArray &records) {
        if (records.isEmpty())
            return;
        groups << Group{opcode, m_position, quint64(records.size())};
        summaryCrc = crcOf(summaryCrc, records);
        write(records);
    };
    summaryWrite(kSchema, m_schemaRecords);
    summaryWrite(kChannel, m_channelRecords);
    Content counts;
    QList<quint16> channels = m_messageCounts.keys();
    std::sort(channels.begin(), channels.end());
    for (quint16 c : channels)
        counts.u16(c).u64(m_messageCounts.value(c));
    summaryWrite(kStatistics, Content()
                                  .u64(m_messages)
                                  .u16(m_schemas)
                                  .u32(m_channels)
                                  .u32(0)
                                  .u32(0)
                                  .u32(quint32(m_chunkIndexes.size()))
                                  .u64(quint64(m_start))
                                  .u64(quint64(m_end))
                                  .bytes32(counts.data())
                                  .record(kStatistics));
    QByteArray indexes;
    for (const ChunkIndex &c : m_chunkIndexes) {
        Content offsets;
        for (auto it = c.messageIndexOffsets.cbegin(); it != c.messageIndexOffsets.cend(); ++it)
            offsets.u16(it.key()).u64(it.value());
        indexes +=
            Content()
                .u64(quint64(c.start))
                .u64(quint64(c.end))
                .u64(c.offset)
                .u64(c.length)
                .bytes32(offsets.data())
                .u64(c.messageIndexLength)
                .text(c.compressedSize < c.uncompressedSize ? QStringLiteral("zstd") : QString())
                .u64(c.compressedSize)
                .u64(c.uncompressedSize)
                .record(kChunkIndex);
    }
    summaryWrite(kChunkIndex, indexes);
    const quint64 offsetsStart = m_position;
    QByteArray offsets;
    for (const Group &g : groups)
        offsets += Content().u8(g.opcode).u64(g.start).u64(g.length).record(kSummaryOffset);
    summaryCrc = crcOf(summaryCrc, offsets);
    write(offsets);
    // The footer's CRC covers the summary through the footer's own offsets.
    Content footerHead;
    footerHead.u8(kFooter).u64(8 + 8 + 4).u64(summaryStart).u64(offsetsStart);
    summaryCrc = crcOf(summaryCrc, footerHead.data());
    write(footerHead.data() + Content().u32(summaryCrc).data());
    write(kMagic);
    return !m_failed;
}

} // namespace markerlabel
