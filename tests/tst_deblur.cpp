#include "detection/deblur.h"
#include "media/blur.h"

#include <QTest>

#include <opencv2/imgproc.hpp>

using namespace markerlabel;

namespace {
// A busy scene of grey rectangles: edges in every direction, like the demo's backgrounds.
cv::Mat scene(cv::Size size, quint64 seed)
{
    cv::RNG rng(seed);
    cv::Mat image(size, CV_8U, cv::Scalar(128));
    for (int i = 0; i < 160; ++i) {
        const cv::Point a(rng.uniform(0, size.width), rng.uniform(0, size.height));
        const cv::Point b = a + cv::Point(rng.uniform(8, 80), rng.uniform(8, 80));
        cv::rectangle(image, a, b, cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
    }
    return image;
}

double angleDistance(double a, double b) // directions: 0 and 180 are the same
{
    const double d = std::fmod(std::abs(a - b), 180.0);
    return std::min(d, 180.0 - d);
}

double rms(const cv::Mat &a, const cv::Mat &b, int inset)
{
    const cv::Rect inner(inset, inset, a.cols - 2 * inset, a.rows - 2 * inset);
    return cv::norm(a(inner), b(inner), cv::NORM_L2) / std::sqrt(double(inner.area()));
}
} // namespace

class TestDeblur : public QObject
{
    Q_OBJECT
private slots:
    void estimatesLinearMotion_data()
    {
        QTest::addColumn<double>("length");
        QTest::addColumn<double>("angle");
        QTest::newRow("short horizontal") << 6.0 << 0.0;
        QTest::newRow("long horizontal") << 20.0 << 2.0;
        QTest::newRow("tilted") << 14.0 << 25.0;
        QTest::newRow("tilted the other way") << 12.0 << 155.0;
        QTest::newRow("vertical") << 16.0 << 92.0;
        QTest::newRow("longest the demo makes at half size") << 26.0 << 178.0;
    }

    // The cepstrum's deepest peak sits at the streak: its length within a pixel or two (the
    // anti-aliased line is a little longer than its nominal length) and its direction.
    void estimatesLinearMotion()
    {
        QFETCH(double, length);
        QFETCH(double, angle);
        cv::Mat image = scene(cv::Size(640, 360), 7);
        blur::motion(image, length, angle);
        const std::optional<deblur::MotionEstimate> estimate =
            deblur::estimateMotion(image, 2.5, 30.0);
        QVERIFY(estimate);
        QVERIFY2(std::abs(estimate->length - length) <= 2.0,
                 qPrintable(QString::number(estimate->length)));
        QVERIFY2(angleDistance(estimate->angleDegrees, angle) <= std::max(6.0, 90.0 / length),
                 qPrintable(QString::number(estimate->angleDegrees)));
    }

    void tellsDefocusFromAStreak_data()
    {
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("isotropic");
        QTest::newRow("streak 6 px") << 6.0 << 0.0 << 0.0 << false;
        QTest::newRow("streak 12 px at 35°") << 12.0 << 35.0 << 0.0 << false;
        QTest::newRow("streak 24 px at 120°") << 24.0 << 120.0 << 0.0 << false;
        QTest::newRow("defocus radius 3") << 0.0 << 0.0 << 3.0 << true;
        QTest::newRow("defocus radius 4") << 0.0 << 0.0 << 4.0 << true;
        QTest::newRow("defocus radius 6") << 0.0 << 0.0 << 6.0 << true;
    }

    // A disc blurs every direction alike: its cepstrum dips all round the circle of the dip's
    // radius, which is about the disc's diameter; a streak's dips in one direction only. The
    // detector deconvolves a disc from isotropy 0.15 up.
    void tellsDefocusFromAStreak()
    {
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, isotropic);
        cv::Mat image = scene(cv::Size(640, 360), 11);
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        const std::optional<deblur::MotionEstimate> estimate =
            deblur::estimateMotion(image, 2.5, 30.0);
        QVERIFY(estimate);
        const QString said =
            QStringLiteral("isotropy %1, radius %2").arg(estimate->isotropy).arg(estimate->length);
        QVERIFY2((estimate->isotropy >= 0.15) == isotropic, qPrintable(said));
        if (isotropic)
            QVERIFY2(std::abs(estimate->length - 2 * defocus) <= 2.0, qPrintable(said));
    }

    void saysNothingAboutImagesItCannotRead()
    {
        QVERIFY(!deblur::estimateMotion(cv::Mat(), 2.5, 30.0));
        QVERIFY(!deblur::estimateMotion(cv::Mat(60, 60, CV_8U, cv::Scalar(0)), 2.5,
                                        30.0)); // too small for 30 px
        // A flat image has no spectrum to speak of: no deepest peak below zero.
        QVERIFY(!deblur::estimateMotion(cv::Mat(360, 640, CV_8U, cv::Scalar(90)), 2.5, 30.0));
    }

    void wienerUndoesTheBlur_data()
    {
        QTest::addColumn<double>("length");
        QTest::addColumn<double>("angle");
        QTest::newRow("horizontal") << 15.0 << 0.0;
        QTest::newRow("tilted") << 11.0 << 30.0;
        QTest::newRow("vertical") << 19.0 << 90.0;
    }

    // Restored with the right kernel, the image is much closer to the sharp one than the blurred
    // image was, and keeps its size, type and brightness.
    void wienerUndoesTheBlur()
    {
        QFETCH(double, length);
        QFETCH(double, angle);
        const cv::Mat sharp = scene(cv::Size(320, 240), 3);
        cv::Mat blurred = sharp.clone();
        blur::motion(blurred, length, angle);
        const cv::Mat restored =
            deblur::wienerDeconvolve(blurred, blur::motionKernel(length, angle), 0.01);
        QCOMPARE(restored.size(), sharp.size());
        QCOMPARE(restored.type(), CV_8U);
        QVERIFY(std::abs(cv::mean(restored)[0] - cv::mean(sharp)[0]) < 3.0);
        const double before = rms(blurred, sharp, 20), after = rms(restored, sharp, 20);
        qInfo("rms %.1f -> %.1f", before, after);
        QVERIFY2(after < 0.7 * before,
                 qPrintable(QStringLiteral("rms %1 -> %2").arg(before).arg(after)));
    }

    void oneRestorerServesSeveralKernels_data()
    {
        QTest::addColumn<bool>("defocused");
        QTest::newRow("streaked scene") << false;
        QTest::newRow("defocused scene") << true;
    }

    // One image restored by a streak and by a disc from one transform of it: each restoration is
    // what a restorer of its own gives (the shared spectrum is not changed by a restoration, so
    // the order does not matter), and the kernel that matches the blur undoes it.
    void oneRestorerServesSeveralKernels()
    {
        QFETCH(bool, defocused);
        const cv::Mat sharp = scene(cv::Size(320, 240), 5);
        cv::Mat blurred = sharp.clone();
        const cv::Mat streak = blur::motionKernel(13, 60), disc = blur::defocusKernel(4);
        if (defocused)
            blur::defocus(blurred, 4);
        else
            blur::motion(blurred, 13, 60);
        const int largest = std::max({streak.cols, streak.rows, disc.cols, disc.rows});
        const deblur::WienerRestorer shared(blurred, largest);
        const cv::Mat first = shared.deconvolve(defocused ? disc : streak, 0.01);
        const cv::Mat other = shared.deconvolve(defocused ? streak : disc, 0.01);
        const cv::Mat again = shared.deconvolve(defocused ? disc : streak, 0.01);
        QCOMPARE(cv::norm(first, again, cv::NORM_INF), 0.0);
        QCOMPARE(cv::norm(other,
                          deblur::WienerRestorer(blurred, largest)
                              .deconvolve(defocused ? streak : disc, 0.01),
                          cv::NORM_INF),
                 0.0);
        const double before = rms(blurred, sharp, 20), after = rms(first, sharp, 20);
        QVERIFY2(after < 0.7 * before,
                 qPrintable(QStringLiteral("rms %1 -> %2").arg(before).arg(after)));
        // A kernel wider than the restorer was made for has no room in its padding.
        QVERIFY_THROWS_EXCEPTION(cv::Exception,
                                 shared.deconvolve(blur::motionKernel(largest + 4, 0), 0.01));
    }
};

QTEST_GUILESS_MAIN(TestDeblur)
#include "tst_deblur.moc"
