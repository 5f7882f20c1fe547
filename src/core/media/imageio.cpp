#include "media/cvimage.h"

#include "files/regularfile.h"
#include "media/imageheader.h"

#include <QBuffer>
#include <QFile>
#include <QFileInfo>
#include <QImageIOHandler>
#include <QImageReader>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace markerlabel {

namespace {
// Behind the header check, OpenCV's own decoders refuse a larger image before they allocate it
// (where a header says one size to the check and another to the decoder). imgcodecs reads the
// limit once, at its first decode: set before main().
const bool decoderLimitSet = [] {
    if (qEnvironmentVariableIsEmpty("OPENCV_IO_MAX_IMAGE_PIXELS"))
        qputenv("OPENCV_IO_MAX_IMAGE_PIXELS", QByteArray::number(kMaxImagePixels));
    return true;
}();
} // namespace

QStringList imageSuffixes()
{
    return {QStringLiteral("jpg"),  QStringLiteral("jpeg"), QStringLiteral("png"),
            QStringLiteral("bmp"),  QStringLiteral("tif"),  QStringLiteral("tiff"),
            QStringLiteral("webp"), QStringLiteral("pgm"),  QStringLiteral("ppm"),
            QStringLiteral("pnm"),  QStringLiteral("jp2")};
}

QStringList videoSuffixes()
{
    return {QStringLiteral("mp4"), QStringLiteral("avi"),  QStringLiteral("mkv"),
            QStringLiteral("mov"), QStringLiteral("webm"), QStringLiteral("m4v"),
            QStringLiteral("mpg"), QStringLiteral("mpeg")};
}

bool hasImageSuffix(const QString &path)
{
    return imageSuffixes().contains(QFileInfo(path).suffix().toLower());
}

bool hasVideoSuffix(const QString &path)
{
    return videoSuffixes().contains(QFileInfo(path).suffix().toLower());
}

namespace {
bool isJpeg(const QByteArray &bytes)
{
    return bytes.size() >= 3 && uchar(bytes[0]) == 0xFF && uchar(bytes[1]) == 0xD8 &&
           uchar(bytes[2]) == 0xFF;
}

// A JPEG cut short has no end-of-image marker near its end (cameras may pad after it).
bool jpegHasEndMarker(const QByteArray &bytes)
{
    const qsizetype from = std::max<qsizetype>(2, bytes.size() - 4096);
    for (qsizetype i = bytes.size() - 2; i >= from; --i)
        if (uchar(bytes[i]) == 0xFF && uchar(bytes[i + 1]) == 0xD9)
            return true;
    return false;
}

bool readWholeFile(const QString &path, QByteArray *bytes, QString *error,
                   FileIdentity *identity = nullptr)
{
    const QFileInfo info(path);
    if (!info.exists() && !info.isSymLink()) {
        *error = QStringLiteral("file does not exist");
        return false;
    }
    if (info.isDir()) {
        *error = QStringLiteral("is a folder, not an image");
        return false;
    }
    QString problem;
    std::optional<QByteArray> read = readRegularFile(path, kMaxImageFileBytes, &problem, identity);
    if (!read) {
        if (!info.exists())
            *error = QStringLiteral("broken symbolic link");
        else if (!info.isFile()) // a FIFO would block, a device never end
            *error = problem;
        else if (info.size() > kMaxImageFileBytes)
            *error =
                QStringLiteral("file is %1 MB, more than the %2 MB an image may have; not read")
                    .arg(info.size() >> 20)
                    .arg(kMaxImageFileBytes >> 20);
        else
            *error = QStringLiteral("cannot read: %1").arg(problem);
        return false;
    }
    *bytes = std::move(*read);
    return true;
}
} // namespace

ImageHeader checkImageFile(const QString &path, const QByteArray &bytes, qint64 maxPixels)
{
    Q_UNUSED(path);
    ImageHeader header;
    if (bytes.isEmpty()) {
        header.error = QStringLiteral("empty file (0 bytes)");
        return header;
    }
    if (isJpeg(bytes) && !jpegHasEndMarker(bytes)) {
        header.error = QStringLiteral("truncated JPEG (no end-of-image marker)");
        return header;
    }
    // The size from the header alone, for every format: no decoder sees a file before it is
    // known to fit.
    const ImageHeaderInfo info = readImageHeader(bytes);
    if (!info.ok()) {
        header.error = info.error;
        return header;
    }
    header.size = info.size;
    if (qint64(header.size.width()) * header.size.height() > maxPixels) {
        header.error = QStringLiteral("image is %1x%2 (%3 MP), over the %4 MP limit")
                           .arg(header.size.width())
                           .arg(header.size.height())
                           .arg(qint64(header.size.width()) * header.size.height() / 1'000'000)
                           .arg(maxPixels / 1'000'000);
        return header;
    }
    header.ok = true;
    return header;
}

namespace {
enum class Decode { Colour, Grey, GreyHalved };

DecodedImage decodeWith(const QString &path, Decode decode, qint64 maxPixels,
                        PixelBudget *budget = nullptr)
{
    DecodedImage result;
    QByteArray bytes;
    if (!readWholeFile(path, &bytes, &result.error, &result.file))
        return result;
    const ImageHeader header = checkImageFile(path, bytes, maxPixels);
    if (!header.ok) {
        result.error = header.error;
        return result;
    }
    if (budget) // a header that does not tell the size takes the whole budget
        result.lease = std::make_shared<PixelBudget::Lease>(budget->acquire(
            header.size.isValid() ? qint64(header.size.width()) * header.size.height()
                                  : budget->capacity()));
    try {
        const cv::Mat raw(1, int(bytes.size()), CV_8UC1, bytes.data());
        // A JPEG is scaled by its decoder; OpenCV would resize other formats with a size
        // rounded down (a 1-pixel image to none), so they are halved here like the frame is.
        const bool scaledByDecoder = decode == Decode::GreyHalved && isJpeg(bytes);
        result.pixels = cv::imdecode(raw, decode == Decode::Colour ? cv::IMREAD_COLOR
                                          : scaledByDecoder        ? cv::IMREAD_REDUCED_GRAYSCALE_2
                                                                   : cv::IMREAD_GRAYSCALE);
        if (decode == Decode::GreyHalved && !scaledByDecoder && !result.pixels.empty())
            cv::resize(result.pixels, result.pixels,
                       cv::Size((result.pixels.cols + 1) / 2, (result.pixels.rows + 1) / 2), 0, 0,
                       cv::INTER_AREA);
    } catch (const cv::Exception &e) {
        result.error =
            QStringLiteral("cannot decode: %1").arg(QString::fromStdString(e.msg).trimmed());
        return result;
    }
    if (result.pixels.empty()) {
        result.error =
            QStringLiteral("not an image OpenCV can decode (corrupt or unsupported format)");
    } else if (qint64(result.pixels.cols) * result.pixels.rows > maxPixels) {
        result.pixels.release();
        result.error = QStringLiteral("image over the %1 MP limit").arg(maxPixels / 1'000'000);
    }
    return result;
}
} // namespace

DecodedImage decodeImage(const QString &path, bool grayscale, qint64 maxPixels, PixelBudget *budget)
{
    return decodeWith(path, grayscale ? Decode::Grey : Decode::Colour, maxPixels, budget);
}

DecodedImage decodeHalvedGray(const QString &path, qint64 maxPixels)
{
    return decodeWith(path, Decode::GreyHalved, maxPixels);
}

QSize orientedSize(const QByteArray &bytes, QSize stored)
{
    QBuffer buffer;
    buffer.setData(bytes);
    buffer.open(QIODevice::ReadOnly);
    QImageReader reader(&buffer);
    reader.setAutoTransform(true);
    if (reader.transformation() & QImageIOHandler::TransformationRotate90)
        stored.transpose();
    return stored;
}

QImage loadDisplayImage(const QString &path, QString *error, qint64 maxPixels)
{
    QString message;
    QByteArray bytes;
    QImage image;
    if (readWholeFile(path, &bytes, &message)) {
        const ImageHeader header = checkImageFile(path, bytes, maxPixels);
        if (!header.ok) {
            message = header.error;
        } else {
            QBuffer buffer(&bytes);
            buffer.open(QIODevice::ReadOnly);
            QImageReader reader(&buffer);
            reader.setAutoTransform(true); // the same EXIF orientation cv::imdecode applies
            image = reader.read();
            if (image.isNull()) {
                // Formats Qt lacks a plugin for (jp2, some TIFF) still display through OpenCV.
                DecodedImage decoded = decodeImage(path, false, maxPixels);
                if (!decoded.pixels.empty())
                    image = toQImage(decoded.pixels);
                else
                    message = decoded.error;
            }
        }
    }
    if (error)
        *error = message;
    return image;
}

QImage toQImage(const cv::Mat &mat)
{
    switch (mat.type()) {
    case CV_8UC1:
        return QImage(mat.data, mat.cols, mat.rows, int(mat.step), QImage::Format_Grayscale8)
            .copy();
    case CV_8UC3:
        return QImage(mat.data, mat.cols, mat.rows, int(mat.step), QImage::Format_BGR888).copy();
    case CV_8UC4: {
        cv::Mat rgba;
        cv::cvtColor(mat, rgba, cv::COLOR_BGRA2RGBA);
        return QImage(rgba.data, rgba.cols, rgba.rows, int(rgba.step), QImage::Format_RGBA8888)
            .copy();
    }
    default:
        return {};
    }
}

cv::Mat toMat(const QImage &image)
{
    const QImage bgr = image.convertToFormat(QImage::Format_BGR888);
    return cv::Mat(bgr.height(), bgr.width(), CV_8UC3, const_cast<uchar *>(bgr.constBits()),
                   size_t(bgr.bytesPerLine()))
        .clone();
}

} // namespace markerlabel
