#include "bag/rosimage.h"

#include "bag/bytecursor.h"

#include <QRegularExpression>
#include <QStringList>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace markerlabel {

std::optional<RosImageType> rosImageTypeOf(const QString &typeName)
{
    if (typeName == u"sensor_msgs/msg/Image" || typeName == u"sensor_msgs/Image")
        return RosImageType::Raw;
    if (typeName == u"sensor_msgs/msg/CompressedImage" ||
        typeName == u"sensor_msgs/CompressedImage")
        return RosImageType::Compressed;
    return std::nullopt;
}

namespace {

// The field reader of one serialization: CDR aligns each primitive to its size (counted from
// the end of the encapsulation header) and ends strings with a NUL; ROS 1 packs everything.
class MessageFields
{
public:
    MessageFields(QByteArrayView bytes, RosSerialization serialization, bool bigEndian)
        : m_cursor(bytes, bigEndian)
        , m_cdr(serialization == RosSerialization::Cdr)
    {
        if (m_cdr)
            m_cursor.skip(4);
    }
    ByteCursor &cursor() { return m_cursor; }
    quint32 u32()
    {
        align(4);
        return m_cursor.u32();
    }
    quint8 u8() { return m_cursor.u8(); }
    QString string()
    {
        const quint32 length = u32();
        QByteArrayView text = m_cursor.bytes(length);
        if (m_cdr && !text.isEmpty() && text.back() == '\0')
            text.chop(1);
        return QString::fromUtf8(text);
    }
    QByteArrayView byteSequence()
    {
        const quint32 count = u32();
        return m_cursor.bytes(count);
    }
    // ROS 1: uint32 seq, time {secs, nsecs}; ROS 2: builtin_interfaces/Time {int32 sec, nanosec}.
    qint64 stampNs()
    {
        if (!m_cdr)
            m_cursor.u32(); // seq
        const quint32 sec = u32();
        const quint32 nanosec = u32();
        const qint64 seconds = m_cdr ? qint64(qint32(sec)) : qint64(sec);
        return seconds * 1'000'000'000 + qint64(nanosec);
    }

private:
    void align(qsizetype size)
    {
        if (m_cdr)
            m_cursor.align(size, 4);
    }
    ByteCursor m_cursor;
    bool m_cdr;
};

// The CDR encapsulation header: representation id 0x0000/0x0001 (CDR big/little endian) or
// 0x0006/0x0007 (XCDR2 plain; Image and CompressedImage have no 8-byte fields, so the layout
// is the same).
std::optional<bool> cdrBigEndian(QByteArrayView message, QString *error)
{
    if (message.size() < 4) {
        *error =
            QStringLiteral("message of %1 bytes is shorter than a CDR header").arg(message.size());
        return std::nullopt;
    }
    const auto kind = quint8(message[1]);
    if (message[0] != 0 || (kind != 0 && kind != 1 && kind != 6 && kind != 7)) {
        *error = QStringLiteral("unknown CDR encapsulation %1 %2")
                     .arg(quint8(message[0]), 2, 16, QChar(u'0'))
                     .arg(kind, 2, 16, QChar(u'0'));
        return std::nullopt;
    }
    return (kind & 1) == 0;
}
} // namespace

std::optional<RosImageMessage> decodeRosImage(QByteArrayView message, RosImageType type,
                                              RosSerialization serialization, QString *error)
{
    QString ignored;
    QString &why = error ? *error : ignored;
    bool bigEndian = false;
    if (serialization == RosSerialization::Cdr) {
        const std::optional<bool> order = cdrBigEndian(message, &why);
        if (!order)
            return std::nullopt;
        bigEndian = *order;
    }
    MessageFields fields(message, serialization, bigEndian);
    RosImageMessage image;
    image.stampNs = fields.stampNs();
    image.frameId = fields.string();
    if (type == RosImageType::Raw) {
        image.height = fields.u32();
        image.width = fields.u32();
        image.encoding = fields.string();
        image.bigEndian = fields.u8() != 0;
        image.step = fields.u32();
    } else {
        image.format = fields.string();
    }
    image.data = fields.byteSequence();
    if (fields.cursor().failed()) {
        why = QStringLiteral("message of %1 bytes ends inside its fields (a length runs past the "
                             "end)")
                  .arg(message.size());
        return std::nullopt;
    }
    return image;
}

namespace {
struct RawLayout {
    int type;       // OpenCV type of the data as stored
    int conversion; // cv::cvtColor code to BGR/grey, or -1 to keep
};

std::optional<RawLayout> rawLayoutOf(const QString &encoding)
{
    static const QHash<QString, RawLayout> layouts{
        {"mono8", {CV_8UC1, -1}},
        {"8UC1", {CV_8UC1, -1}},
        {"mono16", {CV_16UC1, -1}},
        {"16UC1", {CV_16UC1, -1}},
        {"bgr8", {CV_8UC3, -1}},
        {"8UC3", {CV_8UC3, -1}},
        {"rgb8", {CV_8UC3, cv::COLOR_RGB2BGR}},
        {"bgra8", {CV_8UC4, cv::COLOR_BGRA2BGR}},
        {"8UC4", {CV_8UC4, cv::COLOR_BGRA2BGR}},
        {"rgba8", {CV_8UC4, cv::COLOR_RGBA2BGR}},
        {"bgr16", {CV_16UC3, -1}},
        {"16UC3", {CV_16UC3, -1}},
        {"rgb16", {CV_16UC3, cv::COLOR_RGB2BGR}},
        {"bgra16", {CV_16UC4, cv::COLOR_BGRA2BGR}},
        {"rgba16", {CV_16UC4, cv::COLOR_RGBA2BGR}},
        // ROS names a Bayer mosaic by its first row, OpenCV by the second row's two middle
        // pixels: ROS bayer_rggb8 is OpenCV's BayerBG (cv_bridge's mapping).
        {"bayer_rggb8", {CV_8UC1, cv::COLOR_BayerBG2BGR}},
        {"bayer_bggr8", {CV_8UC1, cv::COLOR_BayerRG2BGR}},
        {"bayer_gbrg8", {CV_8UC1, cv::COLOR_BayerGR2BGR}},
        {"bayer_grbg8", {CV_8UC1, cv::COLOR_BayerGB2BGR}},
        {"bayer_rggb16", {CV_16UC1, cv::COLOR_BayerBG2BGR}},
        {"bayer_bggr16", {CV_16UC1, cv::COLOR_BayerRG2BGR}},
        {"bayer_gbrg16", {CV_16UC1, cv::COLOR_BayerGR2BGR}},
        {"bayer_grbg16", {CV_16UC1, cv::COLOR_BayerGB2BGR}},
        {"uyvy", {CV_8UC2, cv::COLOR_YUV2BGR_UYVY}},
        {"yuv422", {CV_8UC2, cv::COLOR_YUV2BGR_UYVY}},
        {"yuyv", {CV_8UC2, cv::COLOR_YUV2BGR_YUYV}},
        {"yuv422_yuy2", {CV_8UC2, cv::COLOR_YUV2BGR_YUYV}},
    };
    const auto it = layouts.constFind(encoding);
    return it == layouts.cend() ? std::nullopt : std::optional<RawLayout>(*it);
}
} // namespace

QString supportedRawEncodings()
{
    return QStringLiteral("mono8 mono16 8UC1 16UC1 rgb8 bgr8 rgba8 bgra8 8UC3 8UC4 rgb16 bgr16 "
                          "rgba16 bgra16 bayer_rggb8 bayer_bggr8 bayer_gbrg8 bayer_grbg8 (and 16) "
                          "uyvy yuv422 yuyv yuv422_yuy2");
}

cv::Mat rawImageToMat(const RosImageMessage &image, QString *error, qint64 maxPixels)
{
    QString ignored;
    QString &why = error ? *error : ignored;
    const std::optional<RawLayout> layout = rawLayoutOf(image.encoding);
    if (!layout) {
        why = QStringLiteral("image encoding '%1' is not supported (supported: %2)")
                  .arg(image.encoding, supportedRawEncodings());
        return {};
    }
    const quint64 rowBytes = quint64(image.width) * quint64(CV_ELEM_SIZE(layout->type));
    if (image.width == 0 || image.height == 0 || image.width > 65535 || image.height > 65535) {
        why = QStringLiteral("image of %1x%2 pixels").arg(image.width).arg(image.height);
        return {};
    }
    if (qint64(image.width) * image.height > maxPixels) {
        why = QStringLiteral("image is %1x%2 (%3 MP), over the %4 MP limit")
                  .arg(image.width)
                  .arg(image.height)
                  .arg(qint64(image.width) * image.height / 1'000'000)
                  .arg(maxPixels / 1'000'000);
        return {};
    }
    if (image.step < rowBytes ||
        quint64(image.data.size()) < quint64(image.step) * (image.height - 1) + rowBytes) {
        why = QStringLiteral("%1 %2x%3 needs step >= %4 and %5 bytes; it has step %6 and %7 bytes")
                  .arg(image.encoding)
                  .arg(image.width)
                  .arg(image.height)
                  .arg(rowBytes)
                  .arg(quint64(image.step) * image.height)
                  .arg(image.step)
                  .arg(image.data.size());
        return {};
    }
    const cv::Mat stored(int(image.height), int(image.width), layout->type,
                         const_cast<char *>(image.data.data()), size_t(image.step));
    const bool wide = CV_MAT_DEPTH(layout->type) == CV_16U;
    const bool swap = wide && image.bigEndian != (QSysInfo::ByteOrder == QSysInfo::BigEndian);
    if (layout->conversion >= 0 && !swap) { // converted straight from the message: one copy
        cv::Mat converted;
        cv::cvtColor(stored, converted, layout->conversion);
        return converted;
    }
    cv::Mat pixels = stored.clone(); // own, contiguous copy: the message buffer goes away
    if (swap) {
        auto *values = reinterpret_cast<quint16 *>(pixels.data);
        for (size_t i = 0, n = pixels.total() * size_t(pixels.channels()); i < n; ++i)
            values[i] = qbswap(values[i]);
    }
    if (layout->conversion < 0)
        return pixels;
    cv::Mat converted;
    cv::cvtColor(pixels, converted, layout->conversion);
    return converted;
}

QString compressedImageSuffix(const RosImageMessage &image)
{
    const QByteArrayView d = image.data;
    if (d.size() >= 3 && quint8(d[0]) == 0xFF && quint8(d[1]) == 0xD8 && quint8(d[2]) == 0xFF)
        return QStringLiteral("jpg");
    if (d.startsWith(QByteArrayView("\x89PNG\r\n\x1a\n", 8)))
        return QStringLiteral("png");
    if (d.startsWith(QByteArrayView("II*\0", 4)) || d.startsWith(QByteArrayView("MM\0*", 4)))
        return QStringLiteral("tiff");
    return {};
}

namespace {
// The fields of one `.msg` section as "type name", comments, constants and defaults dropped;
// any package on Header and Time removed (`std_msgs/Header`, `std_msgs/msg/Header`, `Header`).
QStringList fieldsOf(const QString &section)
{
    QStringList fields;
    static const QRegularExpression space(QStringLiteral("\\s+"));
    for (QString line : section.split(u'\n')) {
        line = line.section(u'#', 0, 0).trimmed();
        if (line.isEmpty() || line.startsWith(QLatin1String("MSG:")))
            continue;
        const QStringList words = line.split(space);
        if (words.size() < 2 || words[1].contains(u'='))
            continue; // a constant (`uint8 FOO=1`) or something that is no field
        QString fieldType = words[0];
        if (fieldType.endsWith(QLatin1String("/Header")) ||
            fieldType.endsWith(QLatin1String("/Time")))
            fieldType = fieldType.section(u'/', -1);
        fields << fieldType + u' ' + words[1];
    }
    return fields;
}

QStringList sectionsOf(const QString &definition)
{
    static const QRegularExpression separator(QStringLiteral("\n={10,}\n"));
    return QString(definition).replace(QLatin1String("\r\n"), QLatin1String("\n")).split(separator);
}
} // namespace

QString checkImageDefinition(const QString &definition, RosImageType type,
                             RosSerialization serialization)
{
    if (definition.trimmed().isEmpty())
        return {};
    const QStringList sections = sectionsOf(definition);
    const QStringList expected =
        type == RosImageType::Raw
            ? QStringList{"Header header",      "uint32 height", "uint32 width", "string encoding",
                          "uint8 is_bigendian", "uint32 step",   "uint8[] data"}
            : QStringList{"Header header", "string format", "uint8[] data"};
    const QStringList found = fieldsOf(sections.value(0));
    if (found != expected)
        return QStringLiteral(
                   "the bag's message definition has fields (%1), not the (%2) read here")
            .arg(found.join(QLatin1String(", ")), expected.join(QLatin1String(", ")));
    const QStringList header = serialization == RosSerialization::Ros1
                                   ? QStringList{"uint32 seq", "time stamp", "string frame_id"}
                                   : QStringList{"Time stamp", "string frame_id"};
    for (const QString &section : sections.mid(1)) {
        const QString name = section.trimmed().section(u'\n', 0, 0).trimmed();
        if (name != u"MSG: std_msgs/Header" && name != u"MSG: std_msgs/msg/Header")
            continue;
        const QStringList headerFound = fieldsOf(section);
        if (headerFound != header)
            return QStringLiteral("the bag's Header definition has fields (%1), not (%2)")
                .arg(headerFound.join(QLatin1String(", ")), header.join(QLatin1String(", ")));
    }
    return {};
}

} // namespace markerlabel
