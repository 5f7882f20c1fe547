#pragma once

#include <QByteArray>
#include <QByteArrayView>
#include <QtEndian>

#include <cstring>

namespace markerlabel {

// Bounds-checked reading of little- or big-endian values from bytes that came from outside (a
// bag's records, a message's serialization). A read past the end sets `failed()` and returns 0
// or an empty view; every later read fails too, so a parser checks once at the end.
class ByteCursor
{
public:
    explicit ByteCursor(QByteArrayView bytes, bool bigEndian = false)
        : m_bytes(bytes)
        , m_bigEndian(bigEndian)
    {}

    bool failed() const { return m_failed; }
    qsizetype position() const { return m_position; }
    qsizetype remaining() const { return m_failed ? 0 : m_bytes.size() - m_position; }
    bool atEnd() const { return remaining() == 0; }

    quint8 u8() { return quint8(take<quint8>()); }
    quint16 u16() { return take<quint16>(); }
    quint32 u32() { return take<quint32>(); }
    quint64 u64() { return take<quint64>(); }

    QByteArrayView bytes(quint64 count)
    {
        if (m_failed || count > quint64(remaining()))
            return fail();
        const QByteArrayView view = m_bytes.sliced(m_position, qsizetype(count));
        m_position += qsizetype(count);
        return view;
    }
    QByteArrayView rest() { return bytes(quint64(remaining())); }
    bool skip(quint64 count)
    {
        bytes(count);
        return !m_failed;
    }
    // Moves to the next multiple of `size` counted from `origin` (CDR counts from the byte after
    // its 4-byte encapsulation header).
    void align(qsizetype size, qsizetype origin = 0)
    {
        const qsizetype offset = (m_position - origin) % size;
        if (offset != 0)
            skip(quint64(size - offset));
    }

private:
    QByteArrayView fail()
    {
        m_failed = true;
        return {};
    }
    template<typename T> T take()
    {
        if (m_failed || qsizetype(sizeof(T)) > remaining()) {
            fail();
            return 0;
        }
        T value;
        std::memcpy(&value, m_bytes.data() + m_position, sizeof(T));
        m_position += qsizetype(sizeof(T));
        return m_bigEndian ? qFromBigEndian(value) : qFromLittleEndian(value);
    }

    QByteArrayView m_bytes;
    qsizetype m_position = 0;
    bool m_bigEndian = false;
    bool m_failed = false;
};

} // namespace markerlabel
