// readImageHeader: the size of every format MarkerLabel reads, from files OpenCV's own encoders
// wrote (odd sizes, so width and height cannot be swapped unseen), and a clear refusal for
// headers that are damaged, cut off or of a format not read.
#include "media/imageheader.h"
#include "testsupport.h"

#include <QTest>

#include <opencv2/imgcodecs.hpp>

using namespace markerlabel;

namespace {
QByteArray encoded(const char *extension, int channels, int width, int height,
                   std::vector<int> params = {})
{
    const cv::Mat image(height, width, channels == 1 ? CV_8UC1 : CV_8UC3, cv::Scalar(90, 140, 40));
    std::vector<uchar> bytes;
    if (!cv::imencode(extension, image, bytes, params))
        return {};
    return QByteArray(reinterpret_cast<const char *>(bytes.data()), qsizetype(bytes.size()));
}
} // namespace

class TestImageHeader : public QObject
{
    Q_OBJECT
private slots:
    void readsTheSizeOfEveryFormat_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("format");
        QTest::addColumn<QSize>("size");
        const int w = 53, h = 37;
        QTest::newRow("jpeg") << encoded(".jpg", 3, w, h) << "jpeg" << QSize(w, h);
        QTest::newRow("jpeg progressive")
            << encoded(".jpg", 3, w, h, {cv::IMWRITE_JPEG_PROGRESSIVE, 1}) << "jpeg" << QSize(w, h);
        QTest::newRow("jpeg grey") << encoded(".jpg", 1, w, h) << "jpeg" << QSize(w, h);
        QTest::newRow("jpeg with exif")
            << test::jpegWithExifOrientation(cv::Mat(h, w, CV_8UC3, cv::Scalar(1, 2, 3)), 6)
            << "jpeg" << QSize(w, h);
        QTest::newRow("png") << encoded(".png", 3, w, h) << "png" << QSize(w, h);
        QTest::newRow("bmp") << encoded(".bmp", 3, w, h) << "bmp" << QSize(w, h);
        QTest::newRow("tiff") << encoded(".tif", 3, w, h) << "tiff" << QSize(w, h);
        QTest::newRow("webp lossy")
            << encoded(".webp", 3, w, h, {cv::IMWRITE_WEBP_QUALITY, 80}) << "webp" << QSize(w, h);
        QTest::newRow("webp lossless")
            << encoded(".webp", 3, w, h, {cv::IMWRITE_WEBP_QUALITY, 101}) << "webp" << QSize(w, h);
        QTest::newRow("pgm") << encoded(".pgm", 1, w, h) << "pnm" << QSize(w, h);
        QTest::newRow("ppm") << encoded(".ppm", 3, w, h) << "pnm" << QSize(w, h);
        QTest::newRow("pam") << encoded(".pam", 3, w, h) << "pnm" << QSize(w, h);
        QTest::newRow("pgm ascii with comment")
            << QByteArray("P2\n# made by hand\n53 37\n255\n1 2 3\n") << "pnm" << QSize(w, h);
        // A comment ends at CR as well, as OpenCV's reader ends it: the size after it counts.
        QTest::newRow("pgm comment ended by CR")
            << QByteArray("P5\n#\r12000 12000\n30 30\n255\n") << "pnm" << QSize(12000, 12000);
        QTest::newRow("jp2") << encoded(".jp2", 3, w, h) << "jp2" << QSize(w, h);
        QTest::newRow("png header claiming 30000x30000")
            << test::pngHeaderClaiming(30000, 30000) << "png" << QSize(30000, 30000);
    }
    void readsTheSizeOfEveryFormat()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, format);
        QFETCH(QSize, size);
        QVERIFY(!bytes.isEmpty());
        const ImageHeaderInfo info = readImageHeader(bytes);
        QVERIFY2(info.ok(), qPrintable(info.error));
        QCOMPARE(info.format, format);
        QCOMPARE(info.size, size);
    }

    void refusesWhatItCannotMeasure_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("errorPart");
        const QByteArray jpeg = encoded(".jpg", 3, 53, 37);
        const QByteArray tiff = encoded(".tif", 3, 53, 37);
        QTest::newRow("empty") << QByteArray() << "not an image format";
        QTest::newRow("text") << QByteArray("just some text\n") << "not an image format";
        QTest::newRow("sun raster") << encoded(".sr", 3, 53, 37) << "not an image format";
        QTest::newRow("radiance hdr") << encoded(".hdr", 3, 53, 37) << "not an image format";
        QTest::newRow("jpeg cut before its frame header") << jpeg.left(20) << "JPEG header";
        QTest::newRow("jpeg of markers only") << QByteArray("\xff\xd8\xff\xd9", 4) << "JPEG header";
        QTest::newRow("jpeg with a zero height")
            << QByteArray("\xff\xd8\xff\xc0\x00\x11\x08\x00\x00\x00\x35", 11) + QByteArray(16, '\0')
            << "DNL";
        QTest::newRow("png without IHDR")
            << QByteArray("\x89PNG\r\n\x1a\n\0\0\0\rIDAT", 16) << "IHDR";
        QTest::newRow("png of size 0") << test::pngHeaderClaiming(0, 10) << "0x10";
        QTest::newRow("tiff with its IFD past the end") << tiff.left(8) << "IFD";
        QTest::newRow("bigtiff") << QByteArray("II+\0\x08\0\0\0", 8) << "BigTIFF";
        QTest::newRow("webp without a known chunk")
            << QByteArray("RIFF\0\0\0\0WEBPJUNK", 16) << "VP8";
        QTest::newRow("pnm without a size") << QByteArray("P6\n") << "width";
        // Two sizes in one header: a decoder may take the other one.
        QByteArray twice("II*\0\x08\0\0\0\x03\0", 10);
        for (const quint32 value : {30000u, 640u}) {
            const quint16 entry[2] = {256, 4};
            const quint32 rest[2] = {1, value};
            twice.append(reinterpret_cast<const char *>(entry), 4);
            twice.append(reinterpret_cast<const char *>(rest), 8);
        }
        {
            const quint16 entry[2] = {257, 4};
            const quint32 rest[2] = {1, 640};
            twice.append(reinterpret_cast<const char *>(entry), 4);
            twice.append(reinterpret_cast<const char *>(rest), 8);
        }
        QTest::newRow("tiff giving its width twice") << twice + QByteArray(64, '\0') << "twice";
        QTest::newRow("jp2 without ihdr")
            << QByteArray("\0\0\0\x0cjP  \r\n\x87\n\0\0\0\x08junk", 20) << "ihdr";
    }
    void refusesWhatItCannotMeasure()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, errorPart);
        const ImageHeaderInfo info = readImageHeader(bytes);
        QVERIFY(!info.ok());
        QVERIFY2(info.error.contains(errorPart), qPrintable(info.error));
    }
};

QTEST_GUILESS_MAIN(TestImageHeader)
#include "tst_imageheader.moc"
