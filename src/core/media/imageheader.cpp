#include "media/imageheader.h"

#include <QByteArray>
#include <QList>

#include <cstdlib>
#include <limits>

#include <optional>

namespace markerlabel {

namespace {
// Bounds-checked reads; nothing past the end.
class Bytes
{
public:
    explicit Bytes(QByteArrayView bytes)
        : m_b(bytes)
    {}
    qsizetype size() const { return m_b.size(); }
    bool has(qsizetype at, qsizetype n) const { return at >= 0 && n >= 0 && at <= size() - n; }
    quint32 u8(qsizetype at) const { return has(at, 1) ? quint8(m_b[at]) : 0; }
    quint32 be16(qsizetype at) const { return (u8(at) << 8) | u8(at + 1); }
    quint32 le16(qsizetype at) const { return u8(at) | (u8(at + 1) << 8); }
    quint32 be32(qsizetype at) const { return (be16(at) << 16) | be16(at + 2); }
    quint32 le32(qsizetype at) const { return le16(at) | (le16(at + 2) << 16); }
    quint32 le24(qsizetype at) const { return le16(at) | (u8(at + 2) << 16); }
    bool startsWith(QByteArrayView prefix, qsizetype at = 0) const
    {
        return has(at, prefix.size()) && m_b.sliced(at, prefix.size()) == prefix;
    }

private:
    QByteArrayView m_b;
};

ImageHeaderInfo told(const char *format, quint64 width, quint64 height)
{
    ImageHeaderInfo info;
    info.format = QLatin1String(format);
    if (width == 0 || height == 0 || width > 0x7FFFFFFF || height > 0x7FFFFFFF)
        info.error = QStringLiteral("%1 header gives a size of %2x%3")
                         .arg(info.format.toUpper())
                         .arg(width)
                         .arg(height);
    else
        info.size = QSize(int(width), int(height));
    return info;
}

ImageHeaderInfo damaged(const char *format, const QString &why)
{
    ImageHeaderInfo info;
    info.format = QLatin1String(format);
    info.error = QStringLiteral("%1 header %2").arg(info.format.toUpper(), why);
    return info;
}

// The frame header (SOF0-SOF15 but DHT, JPG and DAC) gives the size; markers before it are
// skipped by their lengths.
ImageHeaderInfo jpeg(const Bytes &b)
{
    qsizetype at = 2;
    while (b.has(at, 2)) {
        if (b.u8(at) != 0xFF)
            return damaged("jpeg", QStringLiteral("has no marker at byte %1").arg(at));
        const quint32 marker = b.u8(at + 1);
        if (marker == 0xFF) { // fill byte
            ++at;
            continue;
        }
        if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) { // no length
            at += 2;
            continue;
        }
        if (marker == 0xD9 || marker == 0xDA)
            return damaged("jpeg", QStringLiteral("has no frame header before its image data"));
        const quint32 length = b.be16(at + 2);
        if (length < 2 || !b.has(at + 2, length))
            return damaged("jpeg", QStringLiteral("is cut off at byte %1").arg(at));
        const bool frame =
            marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
        if (frame) {
            if (length < 7)
                return damaged("jpeg", QStringLiteral("has a frame header too short"));
            const quint32 height = b.be16(at + 5), width = b.be16(at + 7);
            if (height == 0) // the height would come later (a DNL marker): not supported
                return damaged("jpeg", QStringLiteral("leaves the height to a DNL marker"));
            return told("jpeg", width, height);
        }
        at += 2 + length;
    }
    return damaged("jpeg", QStringLiteral("ends before its frame header"));
}

ImageHeaderInfo png(const Bytes &b)
{
    if (!b.has(8, 16) || !b.startsWith("IHDR", 12))
        return damaged("png", QStringLiteral("has no IHDR chunk first"));
    return told("png", b.be32(16), b.be32(20));
}

ImageHeaderInfo bmp(const Bytes &b)
{
    const quint32 dib = b.le32(14);
    if (dib == 12 && b.has(14, 12)) // OS/2 BITMAPCOREHEADER
        return told("bmp", b.le16(18), b.le16(20));
    if (dib < 40 || !b.has(14, 40))
        return damaged("bmp", QStringLiteral("is cut off or of an unknown kind"));
    const qint32 width = qint32(b.le32(18)), height = qint32(b.le32(22)); // < 0: top-down
    return told("bmp", width < 0 ? 0 : quint64(width),
                height == std::numeric_limits<qint32>::min() ? 0 : quint64(std::abs(height)));
}

// The first IFD's ImageWidth (256) and ImageLength (257), SHORT or LONG.
ImageHeaderInfo tiff(const Bytes &b)
{
    const bool little = b.startsWith("II");
    auto u16 = [&](qsizetype at) { return little ? b.le16(at) : b.be16(at); };
    auto u32 = [&](qsizetype at) { return little ? b.le32(at) : b.be32(at); };
    if (u16(2) == 43)
        return damaged("tiff", QStringLiteral("is BigTIFF, which is not read"));
    const qsizetype ifd = u32(4);
    const quint32 entries = u16(ifd);
    if (!b.has(ifd, 2) || !b.has(ifd + 2, qsizetype(entries) * 12))
        return damaged("tiff", QStringLiteral("has its first IFD past the end"));
    quint64 width = 0, height = 0;
    for (quint32 i = 0; i < entries; ++i) {
        const qsizetype e = ifd + 2 + qsizetype(i) * 12;
        const quint32 tag = u16(e), type = u16(e + 2);
        if (tag != 256 && tag != 257)
            continue;
        quint64 &field = tag == 256 ? width : height;
        // A decoder may take the first of two, this check the other: two are refused.
        if (field != 0)
            return damaged("tiff", QStringLiteral("gives %1 twice")
                                       .arg(tag == 256 ? QStringLiteral("ImageWidth")
                                                       : QStringLiteral("ImageLength")));
        field = type == 3 ? u16(e + 8) : type == 4 ? u32(e + 8) : 0;
    }
    if (width == 0 || height == 0)
        return damaged("tiff", QStringLiteral("does not give ImageWidth and ImageLength"));
    return told("tiff", width, height);
}

ImageHeaderInfo webp(const Bytes &b)
{
    if (b.startsWith("VP8 ", 12)) {
        if (!b.startsWith("\x9d\x01\x2a", 23))
            return damaged("webp", QStringLiteral("has a VP8 frame without its start code"));
        return told("webp", b.le16(26) & 0x3FFF, b.le16(28) & 0x3FFF);
    }
    if (b.startsWith("VP8L", 12)) {
        if (b.u8(20) != 0x2F || !b.has(21, 4))
            return damaged("webp", QStringLiteral("has a VP8L stream without its signature"));
        const quint32 bits = b.le32(21);
        return told("webp", (bits & 0x3FFF) + 1, ((bits >> 14) & 0x3FFF) + 1);
    }
    if (b.startsWith("VP8X", 12)) {
        if (!b.has(24, 6))
            return damaged("webp", QStringLiteral("is cut off in its VP8X chunk"));
        return told("webp", quint64(b.le24(24)) + 1, quint64(b.le24(27)) + 1);
    }
    return damaged("webp", QStringLiteral("has no VP8, VP8L or VP8X chunk first"));
}

// P1-P6: magic, width, height as decimal tokens ('#' comments run to the line's end, CR or LF,
// as OpenCV's reader ends them); P7 (PAM): WIDTH and HEIGHT lines before ENDHDR. Headers are
// short; only the first 4 KiB are read.
ImageHeaderInfo pnm(QByteArrayView bytes)
{
    QByteArray head = bytes.first(std::min<qsizetype>(bytes.size(), 4096)).toByteArray();
    head.replace('\r', '\n');
    QList<QByteArray> tokens;
    for (const QByteArray &line : head.split('\n')) {
        const qsizetype comment = line.indexOf('#');
        for (const QByteArray &t :
             (comment < 0 ? line : line.left(comment)).simplified().split(' '))
            if (!t.isEmpty())
                tokens << t;
        if (tokens.size() >= 3 && head[1] != '7')
            break;
    }
    bool okW = false, okH = false;
    quint64 width = 0, height = 0;
    if (head[1] == '7') {
        for (qsizetype i = 0; i + 1 < tokens.size(); ++i) {
            if (tokens[i] == "WIDTH")
                width = tokens[i + 1].toULongLong(&okW);
            else if (tokens[i] == "HEIGHT")
                height = tokens[i + 1].toULongLong(&okH);
        }
    } else if (tokens.size() >= 3) {
        width = tokens[1].toULongLong(&okW);
        height = tokens[2].toULongLong(&okH);
    }
    if (!okW || !okH)
        return damaged("pnm", QStringLiteral("does not give a width and a height"));
    return told("pnm", width, height);
}

// JP2: boxes (length, type) from the start; the jp2h superbox holds ihdr (height, width).
// A bare codestream: SOC then SIZ (Xsiz, Ysiz, XOsiz, YOsiz).
ImageHeaderInfo jp2(const Bytes &b)
{
    if (b.startsWith("\xff\x4f\xff\x51")) {
        if (!b.has(4, 22))
            return damaged("jp2", QStringLiteral("is cut off in its SIZ marker"));
        const quint64 xs = b.be32(8), ys = b.be32(12), xo = b.be32(16), yo = b.be32(20);
        return told("jp2", xs > xo ? xs - xo : 0, ys > yo ? ys - yo : 0);
    }
    qsizetype at = 0;
    qsizetype end = b.size();
    while (b.has(at, 8) && at < end) {
        quint64 length = b.be32(at);
        qsizetype header = 8;
        if (length == 1) { // the 64-bit length follows
            length = (quint64(b.be32(at + 8)) << 32) | b.be32(at + 12);
            header = 16;
        } else if (length == 0) {
            length = quint64(end - at);
        }
        if (length < quint64(header) || length > quint64(end - at))
            break;
        if (b.startsWith("jp2h", at + 4)) { // a superbox: look inside
            end = at + qsizetype(length);
            at += header;
            continue;
        }
        if (b.startsWith("ihdr", at + 4) && length >= 16)
            return told("jp2", b.be32(at + header + 4), b.be32(at + header));
        at += qsizetype(length);
    }
    return damaged("jp2", QStringLiteral("has no ihdr box"));
}
} // namespace

ImageHeaderInfo readImageHeader(QByteArrayView bytes)
{
    const Bytes b(bytes);
    if (b.startsWith("\xff\xd8\xff"))
        return jpeg(b);
    if (b.startsWith("\x89PNG\r\n\x1a\n"))
        return png(b);
    if (b.startsWith("BM"))
        return bmp(b);
    if (b.startsWith(QByteArrayView("II*\0", 4)) || b.startsWith(QByteArrayView("MM\0*", 4)) ||
        b.startsWith(QByteArrayView("II+\0", 4)) || b.startsWith(QByteArrayView("MM\0+", 4)))
        return tiff(b);
    if (b.startsWith("RIFF") && b.startsWith("WEBP", 8))
        return webp(b);
    if (b.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
        return pnm(bytes);
    if (b.startsWith("\xff\x4f\xff\x51") ||
        b.startsWith(QByteArrayView("\0\0\0\x0cjP  \r\n\x87\n", 12)))
        return jp2(b);
    ImageHeaderInfo info;
    info.error = QStringLiteral("not an image format MarkerLabel reads (JPEG, PNG, BMP, TIFF, "
                                "WebP, PNM, JPEG 2000)");
    return info;
}

} // namespace markerlabel
