#pragma once

#include <QByteArray>
#include <QHash>
#include <QList>
#include <QMap>
#include <QString>

class QIODevice;

namespace markerlabel {

// Writes an indexed MCAP file (https://mcap.dev/spec) to a device, streaming: schemas and
// channels, messages in zstd chunks of about kChunkBytes each followed by their message
// indexes, then the summary (schemas, channels, statistics, chunk indexes, summary offsets) and
// the footer, with the data section's and the summary's CRCs. What Foxglove and @mcap/core's
// indexed reader open without reading the whole file. One thread.
class McapWriter
{
public:
    static constexpr qsizetype kChunkBytes = 1 << 20;

    explicit McapWriter(QIODevice &out, const QString &library);
    // Both return the new record's id.
    quint16 addSchema(const QString &name, const QString &encoding, const QByteArray &data);
    quint16 addChannel(quint16 schemaId, const QString &topic, const QString &messageEncoding,
                       const QMap<QString, QString> &metadata = {});
    void addMessage(quint16 channelId, qint64 logTimeNs, qint64 publishTimeNs,
                    const QByteArray &data);
    // Writes the last chunk, the summary and the footer. False if the device refused a write.
    bool finish();
    bool failed() const { return m_failed; }

private:
    struct ChunkIndex {
        qint64 start = 0, end = 0;
        quint64 offset = 0, length = 0;
        QMap<quint16, quint64> messageIndexOffsets;
        quint64 messageIndexLength = 0;
        quint64 compressedSize = 0, uncompressedSize = 0;
    };
    void write(const QByteArray &bytes);
    void flushChunk();

    QIODevice &m_out;
    bool m_failed = false;
    quint64 m_position = 0;
    quint32 m_dataCrc = 0;
    QByteArray m_schemaRecords, m_channelRecords; // repeated in the summary
    quint16 m_schemas = 0, m_channels = 0;
    // The open chunk: its records, each channel's (log time, offset) pairs, its time span.
    QByteArray m_chunk;
    QMap<quint16, QList<QPair<quint64, quint64>>> m_chunkIndex;
    qint64 m_chunkStart = 0, m_chunkEnd = 0;
    QList<ChunkIndex> m_chunkIndexes;
    QHash<quint16, quint64> m_messageCounts;
    quint64 m_messages = 0;
    qint64 m_start = 0, m_end = 0;
    quint32 m_sequence = 0;
};

} // namespace markerlabel
