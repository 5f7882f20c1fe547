#include "detection/blurmeasure.h"
#include "detection/detectionparams.h"
#include "media/blur.h"
#include "testsupport.h"

#include <QDir>
#include <QFileInfo>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace markerlabel;

namespace {
// A real outdoor photograph (grass, trees, a tripod), at half size as the detector measures it.
cv::Mat photo()
{
    return cv::imread(
        QDir(test::realDataDir()).filePath(QStringLiteral("aruco_test_img_01.jpg")).toStdString(),
        cv::IMREAD_GRAYSCALE);
}

cv::Mat halved(const cv::Mat &image)
{
    cv::Mat half;
    cv::resize(image, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    return half;
}
} // namespace

class TestBlurMeasure : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { QVERIFY(!photo().empty()); }

    void seesBlurInEveryDirection_data()
    {
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("blurred");
        QTest::newRow("sharp") << 0.0 << 0.0 << 0.0 << false;
        QTest::newRow("motion 4 px") << 4.0 << 0.0 << 0.0 << false;
        for (int angle : {0, 60, 120})
            for (double length : {12.0, 20.0, 30.0})
                QTest::addRow("motion %d px at %d°", int(length), angle)
                    << length << double(angle) << 0.0 << true;
        QTest::newRow("defocus 2: still sharp enough") << 0.0 << 0.0 << 2.0 << false;
        QTest::newRow("defocus 6") << 0.0 << 0.0 << 6.0 << true;
        QTest::newRow("defocus 8") << 0.0 << 0.0 << 8.0 << true;
    }

    // On a textured real scene a long streak leaves a high isotropic sharpness; the directional
    // measure sees it at any angle, and defocus as well.
    void seesBlurInEveryDirection()
    {
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, blurred);
        cv::Mat image = photo();
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        // Sensor noise: it must not make a blurred frame look sharp.
        cv::Mat noise(image.size(), CV_16S);
        cv::RNG(5).fill(noise, cv::RNG::NORMAL, 0, 4);
        cv::Mat noisy;
        image.convertTo(noisy, CV_16S);
        noisy += noise;
        noisy.convertTo(image, CV_8U);
        const cv::Mat half = halved(image);
        const double value = blurmeasure::directionalBlur(half);
        QVERIFY2((value > DetectionParams().gate.blurredFrame) == blurred,
                 qPrintable(QString::number(value)));
        // Stopping at the first blurred direction decides the same.
        QCOMPARE(blurmeasure::blurredFrame(half, DetectionParams().gate.blurredFrame), blurred);
    }

    void flatImageIsUnreadable()
    {
        const cv::Mat flat(200, 200, CV_8U, cv::Scalar(90));
        QCOMPARE(blurmeasure::directionalBlur(flat), 1.0);
        QVERIFY(blurmeasure::blurredFrame(flat, DetectionParams().gate.blurredFrame));
    }
};

QTEST_GUILESS_MAIN(TestBlurMeasure)
#include "tst_blurmeasure.moc"
