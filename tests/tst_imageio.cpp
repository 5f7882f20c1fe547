#include "media/cvimage.h"
#include "testsupport.h"

#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgproc.hpp>

using namespace markerlabel;

class TestImageIo : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    static cv::Mat sample(int type = CV_8UC3)
    {
        cv::Mat image(48, 64, type, cv::Scalar::all(0));
        cv::rectangle(image, cv::Rect(4, 4, 20, 30), cv::Scalar::all(255), cv::FILLED);
        return image;
    }

private slots:
    void initTestCase() { QVERIFY(m_dir.isValid()); }

    void badFiles_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("messagePart");
        const QByteArray jpeg = test::encode(sample(), ".jpg");
        const QByteArray png = test::encode(sample(), ".png");
        QTest::newRow("zero bytes") << "empty.jpg" << QByteArray() << "empty file";
        QTest::newRow("truncated jpeg")
            << "cut.jpg" << jpeg.left(jpeg.size() / 2) << "truncated JPEG";
        QTest::newRow("truncated png") << "cut.png" << png.left(png.size() / 2) << "cannot decode";
        QTest::newRow("text named jpg")
            << "notes.jpg" << QByteArray("just some text\n") << "not an image";
        QTest::newRow("decompression bomb")
            << "bomb.png" << test::pngHeaderClaiming(30000, 30000) << "over the 100 MP limit";
    }
    void badFiles()
    {
        QFETCH(QString, name);
        QFETCH(QByteArray, bytes);
        QFETCH(QString, messagePart);
        test::writeBytes(path(name), bytes);
        const DecodedImage decoded = decodeImage(path(name), true);
        QVERIFY(decoded.pixels.empty());
        // A truncated PNG may fail in the decoder or be reported as not decodable: both are clear.
        if (!decoded.error.contains(messagePart))
            QVERIFY2(messagePart == QLatin1String("cannot decode") &&
                         decoded.error.contains(QLatin1String("not an image")),
                     qPrintable(decoded.error));
        QString displayError;
        QVERIFY(loadDisplayImage(path(name), &displayError).isNull());
        QVERIFY(!displayError.isEmpty());
    }

    void missingAndUnreadable()
    {
        QVERIFY(decodeImage(path("nothing-here.jpg"), true)
                    .error.contains(QLatin1String("does not exist")));
        QVERIFY(decodeImage(m_dir.path(), true).error.contains(QLatin1String("folder")));
        if (test::runningAsRoot())
            QSKIP("root reads files without read permission");
        test::writeBytes(path("locked.png"), test::encode(sample(), ".png"));
        QFile::setPermissions(path("locked.png"), QFileDevice::WriteOwner);
        QVERIFY(decodeImage(path("locked.png"), true).error.contains(QLatin1String("cannot read")));
    }

    void goodFiles_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QByteArray>("bytes");
        cv::Mat deep;
        sample().convertTo(deep, CV_16UC3, 257);
        cv::Mat rgba;
        cv::cvtColor(sample(), rgba, cv::COLOR_BGR2BGRA);
        QTest::newRow("png named jpg") << "really-png.jpg" << test::encode(sample(), ".png");
        QTest::newRow("one pixel")
            << "dot.png" << test::encode(cv::Mat(1, 1, CV_8UC3, cv::Scalar(9, 9, 9)), ".png");
        QTest::newRow("16-bit png") << "deep.png" << test::encode(deep, ".png");
        QTest::newRow("grayscale") << "grey.png" << test::encode(sample(CV_8UC1), ".png");
        QTest::newRow("rgba") << "alpha.png" << test::encode(rgba, ".png");
        QTest::newRow("space and non-ascii name")
            << "Bild mit Ümlaut ü.jpg" << test::encode(sample(), ".jpg");
    }
    void goodFiles()
    {
        QFETCH(QString, name);
        QFETCH(QByteArray, bytes);
        test::writeBytes(path(name), bytes);
        const DecodedImage grey = decodeImage(path(name), true);
        QVERIFY2(!grey.pixels.empty(), qPrintable(grey.error));
        QCOMPARE(grey.pixels.type(), CV_8UC1);
        const DecodedImage colour = decodeImage(path(name), false);
        QCOMPARE(colour.pixels.type(), CV_8UC3);
        // Halved while decoding (JPEG) or after (other formats): the frame at half size.
        const DecodedImage halved = decodeHalvedGray(path(name));
        QVERIFY2(!halved.pixels.empty(), qPrintable(halved.error));
        QCOMPARE(halved.pixels.type(), CV_8UC1);
        QCOMPARE(halved.pixels.cols, (grey.pixels.cols + 1) / 2);
        QCOMPARE(halved.pixels.rows, (grey.pixels.rows + 1) / 2);
        const QImage shown = loadDisplayImage(path(name));
        QVERIFY(!shown.isNull());
        QCOMPARE(shown.size(), QSize(grey.pixels.cols, grey.pixels.rows));
    }

    // Detection (OpenCV) and display (Qt) must agree on EXIF orientation, pixel for pixel.
    void exifOrientation_data()
    {
        QTest::addColumn<int>("orientation");
        QTest::addColumn<QSize>("size");
        QTest::newRow("normal") << 1 << QSize(64, 48);
        QTest::newRow("rotate 180") << 3 << QSize(64, 48);
        QTest::newRow("rotate 90 cw") << 6 << QSize(48, 64);
        QTest::newRow("rotate 90 ccw") << 8 << QSize(48, 64);
    }
    void exifOrientation()
    {
        QFETCH(int, orientation);
        QFETCH(QSize, size);
        const QString file = path(QStringLiteral("exif-%1.jpg").arg(orientation));
        test::writeBytes(file, test::jpegWithExifOrientation(sample(), orientation));
        const DecodedImage decoded = decodeImage(file, true);
        QCOMPARE(QSize(decoded.pixels.cols, decoded.pixels.rows), size);
        const QImage shown = loadDisplayImage(file).convertToFormat(QImage::Format_Grayscale8);
        QCOMPARE(shown.size(), size);
        // The bright rectangle must sit in the same place in both.
        int mismatches = 0;
        for (int y = 0; y < size.height(); ++y)
            for (int x = 0; x < size.width(); ++x)
                if (std::abs(int(decoded.pixels.at<uchar>(y, x)) - int(qGray(shown.pixel(x, y)))) >
                    60)
                    ++mismatches;
        QVERIFY2(mismatches < size.width() * size.height() / 50,
                 qPrintable(QString::number(mismatches)));
        // Halved while decoding, oriented alike (what the suggestions track on).
        const DecodedImage halved = decodeHalvedGray(file);
        QCOMPARE(QSize(halved.pixels.cols, halved.pixels.rows), size / 2);
        cv::Mat expected;
        cv::resize(decoded.pixels, expected, halved.pixels.size(), 0, 0, cv::INTER_AREA);
        QVERIFY2(cv::norm(expected, halved.pixels, cv::NORM_INF) <= 40,
                 qPrintable(QString::number(cv::norm(expected, halved.pixels, cv::NORM_INF))));
    }

    void conversionBoundary()
    {
        const cv::Mat bgr = sample();
        const QImage image = toQImage(bgr);
        QCOMPARE(image.size(), QSize(64, 48));
        QCOMPARE(qRed(image.pixel(10, 10)), 255);
        QCOMPARE(qRed(image.pixel(40, 40)), 0);
        const cv::Mat back = toMat(image);
        QCOMPARE(cv::norm(back, bgr, cv::NORM_INF), 0.0);
    }
};

QTEST_GUILESS_MAIN(TestImageIo)
#include "tst_imageio.moc"
