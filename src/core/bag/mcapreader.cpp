#include "bag/bagstorage.h"

#include "bag/bytecursor.h"
#include "bag/decompress.h"

#include <QHash>
#include <QIODevice>

// MCAP, after the specification (foxglove/mcap website/docs/spec): magic, then records of
// <opcode u8><length u64><content>; chunks hold Schema, Channel and Message records. Only the
// data section is read: it has everything, also in a file a crash left without a summary.

namespace markerlabel {

namespace {
enum Opcode : quint8 {
    kHeader = 0x01,
    kFooter = 0x02,
    kSchema = 0x03,
    kChannel = 0x04,
    kMessage = 0x05,
    kChunk = 0x06,
    kDataEnd = 0x0F,
};
const QByteArray kMagic("\x89MCAP0\r\n", 8);

QString text(ByteCursor &c)
{
    return QString::fromUtf8(c.bytes(c.u32()));
}

class McapReader : public BagStorageReader
{
public:
    explicit McapReader(std::unique_ptr<QIODevice> device)
        : m_device(std::move(device))
    {
        m_bytesTotal = m_device->size();
    }

    bool read(const Visitor &visit) override
    {
        m_visit = &visit;
        if (m_device->read(8) != kMagic)
            return fail(QStringLiteral("not an MCAP file (no MCAP magic at byte 0)"));
        m_bytesRead = 8;
        for (;;) {
            const qint64 position = m_device->pos();
            const QByteArray head = m_device->read(9);
            if (head.isEmpty())
                return fail(QStringLiteral("ends at byte %1 without a footer (cut off?); "
                                           "every complete record before it was read")
                                .arg(position));
            ByteCursor c(head);
            const quint8 opcode = c.u8();
            const quint64 length = c.u64();
            if (c.failed() || length > quint64(m_bytesTotal - position - 9)) {
                if (!c.failed() && opcode == kChunk)
                    readCutChunk(m_device->readAll(), position);
                return fail(QStringLiteral("cut off at byte %1: a record of %2 bytes does not fit "
                                           "in the file; every complete record before it was read")
                                .arg(position)
                                .arg(c.failed() ? 0 : length));
            }
            if (opcode == kFooter || opcode == kDataEnd)
                return true; // the summary repeats what the data section said
            bool keepGoing = true;
            if (opcode == kChunk || opcode == kSchema || opcode == kChannel || opcode == kMessage) {
                if (length > decompress::kMaxBlockBytes)
                    return fail(QStringLiteral("record at byte %1 is %2 bytes, more than the %3 "
                                               "read at once (damaged?)")
                                    .arg(position)
                                    .arg(length)
                                    .arg(decompress::kMaxBlockBytes));
                m_content = m_device->read(qint64(length));
                if (quint64(m_content.size()) != length)
                    return fail(QStringLiteral("cannot read %1 bytes at byte %2")
                                    .arg(length)
                                    .arg(position));
                if (!record(opcode, m_content, position, keepGoing))
                    return false;
            } else if (!m_device->skip(qint64(length))) {
                return fail(QStringLiteral("cannot skip record at byte %1").arg(position));
            }
            m_bytesRead = m_device->pos();
            if (!keepGoing)
                return true;
        }
    }

private:
    bool record(quint8 opcode, QByteArrayView content, qint64 position, bool &keepGoing)
    {
        switch (opcode) {
        case kSchema:
            return schema(content, position);
        case kChannel:
            return channel(content, position);
        case kMessage:
            return message(content, position, keepGoing);
        case kChunk:
            return chunk(content, position, keepGoing);
        default:
            return true; // records MarkerLabel does not need (readers must skip unknown ones)
        }
    }

    bool schema(QByteArrayView content, qint64 position)
    {
        ByteCursor c(content);
        const quint16 id = c.u16();
        Schema s{text(c), text(c), {}};
        s.data = QString::fromUtf8(c.bytes(c.u32()));
        if (c.failed())
            return fail(QStringLiteral("schema record at byte %1 is damaged").arg(position));
        m_schemas.insert(id, s);
        return true;
    }

    bool channel(QByteArrayView content, qint64 position)
    {
        ByteCursor c(content);
        const quint16 id = c.u16();
        const quint16 schemaId = c.u16();
        BagConnection connection;
        connection.topic = text(c);
        const QString encoding = text(c);
        if (c.failed())
            return fail(QStringLiteral("channel record at byte %1 is damaged").arg(position));
        if (m_channels.contains(id))
            return true; // chunks may repeat a channel
        const Schema schema = m_schemas.value(schemaId);
        connection.type = schema.name;
        if (schema.encoding == u"ros2msg" || schema.encoding == u"ros1msg")
            connection.definition = schema.data;
        connection.serialization =
            encoding == u"ros1" ? RosSerialization::Ros1 : RosSerialization::Cdr;
        connection.serializationKnown = encoding == u"cdr" || encoding == u"ros1";
        m_channels.insert(id, int(m_connections.size()));
        m_connections.append(connection);
        return true;
    }

    bool message(QByteArrayView content, qint64 position, bool &keepGoing)
    {
        ByteCursor c(content);
        const quint16 channelId = c.u16();
        c.u32(); // sequence
        const quint64 logTime = c.u64();
        c.u64(); // publish time
        if (c.failed())
            return fail(QStringLiteral("message record at byte %1 is damaged").arg(position));
        const auto it = m_channels.constFind(channelId);
        if (it == m_channels.cend())
            return fail(QStringLiteral("message at byte %1 names channel %2, which no channel "
                                       "record declared before it")
                            .arg(position)
                            .arg(channelId));
        keepGoing = (*m_visit)(BagRecord{*it, qint64(logTime), c.rest(), position});
        return true;
    }

    bool chunk(QByteArrayView content, qint64 position, bool &keepGoing)
    {
        ByteCursor c(content);
        c.u64(); // message start time
        c.u64(); // message end time
        const quint64 uncompressedSize = c.u64();
        const quint32 crc = c.u32();
        const QString compression = text(c);
        const QByteArrayView records = c.bytes(c.u64());
        if (c.failed())
            return fail(QStringLiteral("chunk at byte %1 is damaged: its lengths run past its "
                                       "record")
                            .arg(position));
        QByteArrayView plain = records;
        QString why;
        bool ok = true;
        if (compression == u"zstd")
            ok = decompress::zstd(records, uncompressedSize, m_chunk, &why);
        else if (compression == u"lz4")
            ok = decompress::lz4Frame(records, uncompressedSize, m_chunk, &why);
        else if (!compression.isEmpty())
            return fail(QStringLiteral("chunk at byte %1 uses compression '%2', which is not "
                                       "supported (zstd, lz4 or none)")
                            .arg(position)
                            .arg(compression));
        else if (quint64(records.size()) != uncompressedSize)
            ok = false,
            why = QStringLiteral("%1 bytes, %2 declared").arg(records.size()).arg(uncompressedSize);
        if (!ok)
            return fail(QStringLiteral("chunk at byte %1 is damaged: %2").arg(position).arg(why));
        if (!compression.isEmpty())
            plain = m_chunk;
        if (crc != 0 && decompress::crc32(plain) != crc)
            return fail(
                QStringLiteral("chunk at byte %1 fails its CRC check (damaged)").arg(position));
        return chunkRecords(plain, position, keepGoing);
    }

    // The complete records of an uncompressed chunk a crash cut off (compressed data cut off
    // cannot be read at all).
    void readCutChunk(QByteArrayView content, qint64 position)
    {
        ByteCursor c(content);
        c.skip(8 + 8 + 8 + 4);
        const QString compression = text(c);
        c.u64();
        bool keepGoing = true;
        if (!c.failed() && compression.isEmpty())
            chunkRecords(c.rest(), position, keepGoing, true);
    }

    bool chunkRecords(QByteArrayView records, qint64 chunkPosition, bool &keepGoing,
                      bool cut = false)
    {
        ByteCursor c(records);
        while (!c.atEnd() && keepGoing) {
            const quint8 opcode = c.u8();
            const QByteArrayView content = c.bytes(c.u64());
            if (c.failed() && cut)
                return true;
            if (c.failed())
                return fail(QStringLiteral("chunk at byte %1 is damaged: a record runs past its "
                                           "end")
                                .arg(chunkPosition));
            // Inner positions are named by their chunk: that is where a user can look.
            if (opcode != kChunk && !record(opcode, content, chunkPosition, keepGoing))
                return false;
        }
        return true;
    }

    struct Schema {
        QString name;
        QString encoding;
        QString data;
    };
    std::unique_ptr<QIODevice> m_device;
    const Visitor *m_visit = nullptr;
    QHash<quint16, Schema> m_schemas;
    QHash<quint16, int> m_channels; // channel id -> connection index
    QByteArray m_content;
    QByteArray m_chunk;
};
} // namespace

std::optional<McapSummary> readMcapSummary(QIODevice &device)
{
    // The footer: <0x02><length 20><summary start u64><summary offset start u64><crc u32>, magic.
    const qint64 size = device.size();
    if (size < 8 + 37 || !device.seek(size - 37))
        return std::nullopt;
    const QByteArray tail = device.read(37);
    ByteCursor footer(tail);
    const quint8 opcode = footer.u8();
    const quint64 length = footer.u64();
    const quint64 summaryStart = footer.u64();
    if (opcode != kFooter || length != 20 || tail.right(8) != kMagic || summaryStart == 0 ||
        summaryStart >= quint64(size - 37) || !device.seek(qint64(summaryStart)))
        return std::nullopt;
    const QByteArray summary = device.read(size - 37 - qint64(summaryStart));
    ByteCursor c(summary);
    QHash<quint16, std::pair<QString, QString>> schemas; // id -> name, definition (ros2msg)
    QHash<quint16, int> channels;
    McapSummary result;
    QHash<quint16, qint64> counts;
    while (!c.atEnd()) {
        const quint8 op = c.u8();
        ByteCursor r(c.bytes(c.u64()));
        if (c.failed())
            return std::nullopt;
        if (op == kSchema) {
            const quint16 id = r.u16();
            const QString name = text(r);
            const QString encoding = text(r);
            const QString data = QString::fromUtf8(r.bytes(r.u32()));
            schemas.insert(
                id, {name, encoding == u"ros2msg" || encoding == u"ros1msg" ? data : QString()});
        } else if (op == kChannel) {
            const quint16 id = r.u16();
            const auto [type, definition] = schemas.value(r.u16());
            BagConnection connection{text(r), type, definition, RosSerialization::Cdr, true};
            const QString encoding = text(r);
            connection.serialization =
                encoding == u"ros1" ? RosSerialization::Ros1 : RosSerialization::Cdr;
            connection.serializationKnown = encoding == u"cdr" || encoding == u"ros1";
            channels.insert(id, int(result.connections.size()));
            result.connections << connection;
        } else if (op == 0x0B) { // Statistics
            r.skip(8 + 2 + 4 + 4 + 4 + 4);
            result.startNs = qint64(r.u64());
            result.endNs = qint64(r.u64());
            ByteCursor map(r.bytes(r.u32()));
            while (!map.atEnd() && !map.failed()) {
                const quint16 channel = map.u16();
                counts.insert(channel, qint64(map.u64()));
            }
        }
        if (r.failed())
            return std::nullopt;
    }
    if (counts.isEmpty() && !result.connections.isEmpty())
        return std::nullopt; // no statistics: counting needs the data
    result.messageCounts.fill(0, result.connections.size());
    for (auto it = channels.cbegin(); it != channels.cend(); ++it)
        result.messageCounts[it.value()] = counts.value(it.key());
    return result;
}

std::unique_ptr<BagStorageReader> makeMcapReader(std::unique_ptr<QIODevice> device)
{
    return std::make_unique<McapReader>(std::move(device));
}

} // namespace markerlabel
