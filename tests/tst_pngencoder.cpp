// The fast PNG writer of raw bag frames: what OpenCV (libpng) reads back is the very image, for
// every depth and channel count it takes, odd sizes and values that show a byte-order slip.
#include "media/pngencoder.h"

#include <QTest>

#include <opencv2/imgcodecs.hpp>

using namespace markerlabel;

class TestPngEncoder : public QObject
{
    Q_OBJECT
private slots:
    void readsBackIdentical_data()
    {
        QTest::addColumn<int>("type");
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::newRow("grey 8") << CV_8UC1 << 37 << 11;
        QTest::newRow("BGR 8") << CV_8UC3 << 64 << 48;
        QTest::newRow("grey 16") << CV_16UC1 << 17 << 9;
        QTest::newRow("BGR 16") << CV_16UC3 << 5 << 3;
        QTest::newRow("one pixel") << CV_8UC3 << 1 << 1;
    }
    void readsBackIdentical()
    {
        QFETCH(int, type);
        QFETCH(int, width);
        QFETCH(int, height);
        cv::Mat image(height, width, type);
        cv::randu(image, 0, CV_MAT_DEPTH(type) == CV_16U ? 65535 : 255);
        const QByteArray png = encodePngFast(image);
        QVERIFY(png.startsWith("\x89PNG"));
        const cv::Mat raw(1, int(png.size()), CV_8U, const_cast<char *>(png.constData()));
        const cv::Mat back = cv::imdecode(raw, cv::IMREAD_UNCHANGED);
        QCOMPARE(back.type(), image.type());
        QCOMPARE(back.size(), image.size());
        QCOMPARE(cv::norm(back, image, cv::NORM_INF), 0.0);
    }

    void refusesWhatPngDoesNotHold()
    {
        QVERIFY(encodePngFast(cv::Mat()).isEmpty());
        QVERIFY(encodePngFast(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0.5))).isEmpty());
        QVERIFY(encodePngFast(cv::Mat(4, 4, CV_8UC2, cv::Scalar(1))).isEmpty());
    }
};

QTEST_GUILESS_MAIN(TestPngEncoder)
#include "tst_pngencoder.moc"
