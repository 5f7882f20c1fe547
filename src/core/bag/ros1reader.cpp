#include "bag/bagstorage.h"

#include "bag/bytecursor.h"
#include "bag/decompress.h"

#include <QHash>
#include <QIODevice>

// ROS 1 bag format 2.0 (wiki.ros.org/Bags/Format/2.0): "#ROSBAG V2.0\n", then records of
// <header length u32><header><data length u32><data>; a header is <u32 length>name=value
// fields, its `op` field says what the record is. Chunks hold connections and message data.

namespace markerlabel {

namespace {
enum Op : quint8 {
    kMessageData = 0x02,
    kChunk = 0x05,
    kConnection = 0x07,
};
const QByteArray kMagic("#ROSBAG V2.0\n");

using Fields = QHash<QByteArray, QByteArrayView>;

// name=value fields; false for one that runs past the end or has no '='.
bool parseFields(QByteArrayView bytes, Fields &fields)
{
    fields.clear();
    ByteCursor c(bytes);
    while (!c.atEnd()) {
        const QByteArrayView field = c.bytes(c.u32());
        const qsizetype equals = field.indexOf('=');
        if (c.failed() || equals < 0)
            return false;
        fields.insert(field.first(equals).toByteArray(), field.sliced(equals + 1));
    }
    return true;
}

std::optional<quint32> u32Field(const Fields &fields, const char *name)
{
    const QByteArrayView v = fields.value(name);
    if (v.size() != 4)
        return std::nullopt;
    ByteCursor c(v);
    return c.u32();
}

class Ros1Reader : public BagStorageReader
{
public:
    explicit Ros1Reader(std::unique_ptr<QIODevice> device)
        : m_device(std::move(device))
    {
        m_bytesTotal = m_device->size();
    }

    bool read(const Visitor &visit) override
    {
        m_visit = &visit;
        if (m_device->read(kMagic.size()) != kMagic)
            return fail(QStringLiteral("not a ROS 1 bag of format 2.0 (no '#ROSBAG V2.0' line)"));
        for (;;) {
            const qint64 position = m_device->pos();
            m_bytesRead = position;
            if (position == m_bytesTotal)
                return true;
            if (!readRecord(position)) {
                readCutChunk(position);
                return false;
            }
            bool keepGoing = true;
            if (!record(m_header, m_data, position, false, keepGoing))
                return false;
            if (!keepGoing)
                return true;
        }
    }

private:
    // Reads one record's header and data into m_header / m_data. A record the file's end cuts
    // off leaves what there is in them, m_cut set.
    bool readRecord(qint64 position)
    {
        m_cut = false;
        m_header.clear();
        m_data.clear();
        for (QByteArray *part : {&m_header, &m_data}) {
            const QByteArray length = m_device->read(4);
            ByteCursor c(length);
            const quint32 n = c.u32();
            if (c.failed() || qint64(n) > m_bytesTotal - m_device->pos()) {
                m_cut = !c.failed();
                *part = m_device->readAll();
                return fail(QStringLiteral("cut off at byte %1: the record there does not fit in "
                                           "the file; every complete record before it was read")
                                .arg(position));
            }
            if (n > decompress::kMaxBlockBytes)
                return fail(QStringLiteral("the record at byte %1 is %2 bytes, more than the %3 "
                                           "read at once (damaged?)")
                                .arg(position)
                                .arg(n)
                                .arg(decompress::kMaxBlockBytes));
            *part = m_device->read(n);
            if (part->size() != qsizetype(n))
                return fail(QStringLiteral("cannot read the record at byte %1").arg(position));
        }
        return true;
    }

    // A crash while rosbag wrote a chunk leaves it cut off: its complete message records (of
    // an uncompressed chunk) are read; the error stays the cut.
    void readCutChunk(qint64 position)
    {
        Fields fields;
        if (!m_cut || !parseFields(m_header, fields) ||
            fields.value("op") != QByteArrayView("\x05", 1) ||
            fields.value("compression") != QByteArrayView("none"))
            return;
        const QString error = m_error;
        ByteCursor c(m_data);
        bool keepGoing = true;
        while (!c.atEnd() && keepGoing) {
            const QByteArrayView innerHeader = c.bytes(c.u32());
            const QByteArrayView innerData = c.bytes(c.u32());
            if (c.failed() || !record(innerHeader, innerData, position, true, keepGoing))
                break;
        }
        m_error = error;
    }

    bool record(QByteArrayView header, QByteArrayView data, qint64 position, bool inChunk,
                bool &keepGoing)
    {
        Fields fields;
        if (!parseFields(header, fields) || fields.value("op").size() != 1)
            return fail(QStringLiteral("record at byte %1 has a damaged header").arg(position));
        switch (quint8(fields.value("op")[0])) {
        case kChunk:
            if (inChunk)
                return fail(QStringLiteral("chunk at byte %1 holds another chunk").arg(position));
            return chunk(fields, data, position, keepGoing);
        case kConnection:
            return connection(fields, data, position);
        case kMessageData:
            return message(fields, data, position, keepGoing);
        default:
            return true; // bag header, index data, chunk info
        }
    }

    bool chunk(const Fields &fields, QByteArrayView data, qint64 position, bool &keepGoing)
    {
        const QString compression = QString::fromUtf8(fields.value("compression"));
        const std::optional<quint32> size = u32Field(fields, "size");
        if (!size)
            return fail(QStringLiteral("chunk at byte %1 has no size").arg(position));
        QString why;
        bool ok = true;
        QByteArrayView plain = data;
        if (compression == u"bz2")
            ok = decompress::bzip2(data, *size, m_chunk, &why);
        else if (compression == u"lz4")
            ok = decompress::lz4Frame(data, *size, m_chunk, &why);
        else if (compression != u"none")
            return fail(QStringLiteral("chunk at byte %1 uses compression '%2', which is not "
                                       "supported (none, bz2 or lz4)")
                            .arg(position)
                            .arg(compression));
        else if (quint64(data.size()) != *size)
            ok = false, why = QStringLiteral("%1 bytes, %2 declared").arg(data.size()).arg(*size);
        if (!ok)
            return fail(QStringLiteral("chunk at byte %1 is damaged: %2").arg(position).arg(why));
        if (compression != u"none")
            plain = m_chunk;
        ByteCursor c(plain);
        while (!c.atEnd() && keepGoing) {
            const QByteArrayView innerHeader = c.bytes(c.u32());
            const QByteArrayView innerData = c.bytes(c.u32());
            if (c.failed())
                return fail(QStringLiteral("chunk at byte %1 is damaged: a record runs past its "
                                           "end")
                                .arg(position));
            if (!record(innerHeader, innerData, position, true, keepGoing))
                return false;
        }
        return true;
    }

    bool connection(const Fields &fields, QByteArrayView data, qint64 position)
    {
        const std::optional<quint32> id = u32Field(fields, "conn");
        Fields description;
        if (!id || !parseFields(data, description))
            return fail(QStringLiteral("connection record at byte %1 is damaged").arg(position));
        if (m_connectionIndex.contains(*id))
            return true; // the index section repeats every connection
        BagConnection c;
        c.topic = QString::fromUtf8(fields.value("topic"));
        c.type = QString::fromUtf8(description.value("type"));
        c.definition = QString::fromUtf8(description.value("message_definition"));
        c.serialization = RosSerialization::Ros1;
        m_connectionIndex.insert(*id, int(m_connections.size()));
        m_connections.append(c);
        return true;
    }

    bool message(const Fields &fields, QByteArrayView data, qint64 position, bool &keepGoing)
    {
        const std::optional<quint32> id = u32Field(fields, "conn");
        const QByteArrayView time = fields.value("time");
        if (!id || time.size() != 8)
            return fail(QStringLiteral("message record at byte %1 is damaged").arg(position));
        ByteCursor t(time);
        const quint32 secs = t.u32();
        const quint32 nsecs = t.u32();
        const auto it = m_connectionIndex.constFind(*id);
        if (it == m_connectionIndex.cend())
            return fail(QStringLiteral("message at byte %1 names connection %2, which no "
                                       "connection record declared before it")
                            .arg(position)
                            .arg(*id));
        keepGoing =
            (*m_visit)(BagRecord{*it, qint64(secs) * 1'000'000'000 + nsecs, data, position});
        return true;
    }

    std::unique_ptr<QIODevice> m_device;
    const Visitor *m_visit = nullptr;
    QHash<quint32, int> m_connectionIndex;
    QByteArray m_header;
    QByteArray m_data;
    QByteArray m_chunk;
    bool m_cut = false;
};
} // namespace

std::unique_ptr<BagStorageReader> makeRos1Reader(std::unique_ptr<QIODevice> device)
{
    return std::make_unique<Ros1Reader>(std::move(device));
}

} // namespace markerlabel
