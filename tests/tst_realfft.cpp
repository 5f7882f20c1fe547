#include "detection/realfft.h"

#include <QTest>

using namespace markerlabel;
using deblur::RealFft2d;

namespace {
cv::Mat randomPlane(cv::Size size, quint64 seed)
{
    cv::Mat plane(size, CV_32F);
    cv::RNG rng(seed);
    rng.fill(plane, cv::RNG::UNIFORM, -1.0, 1.0);
    return plane;
}

// The largest difference between RealFft2d's transposed half spectrum and cv::dft's full one.
double largestDifferenceFromOpenCv(const cv::Mat &plane, const cv::Mat &spectrum)
{
    cv::Mat expected;
    cv::dft(plane, expected, cv::DFT_COMPLEX_OUTPUT);
    double largest = 0;
    for (int u = 0; u < spectrum.rows; ++u)
        for (int v = 0; v < spectrum.cols; ++v) {
            const cv::Vec2f a = spectrum.at<cv::Vec2f>(u, v), b = expected.at<cv::Vec2f>(v, u);
            largest =
                std::max({largest, double(std::abs(a[0] - b[0])), double(std::abs(a[1] - b[1]))});
        }
    return largest;
}
} // namespace

class TestRealFft : public QObject
{
    Q_OBJECT
private slots:
    void fastSizeIsASmoothMultiple_data()
    {
        QTest::addColumn<QSize>("atLeast");
        QTest::addColumn<QSize>("expected");
        QTest::newRow("already fast") << QSize(640, 384) << QSize(640, 384);
        QTest::newRow("half of 1280x720") << QSize(640, 360) << QSize(640, 384);
        QTest::newRow("padded half image") << QSize(702, 422) << QSize(768, 432);
        QTest::newRow("padded quarter image") << QSize(382, 242) << QSize(384, 256);
        QTest::newRow("7 is no factor") << QSize(700, 440) << QSize(768, 480);
        QTest::newRow("tiny") << QSize(1, 1) << QSize(32, 16);
    }

    // A width that is a multiple of 32 and a height that is a multiple of 16, with no prime
    // factor above 5: what PFFFT's real and complex transforms take.
    void fastSizeIsASmoothMultiple()
    {
        QFETCH(QSize, atLeast);
        QFETCH(QSize, expected);
        const cv::Size size = RealFft2d::fastSize({atLeast.width(), atLeast.height()});
        QCOMPARE(QSize(size.width, size.height), expected);
    }

    void matchesOpenCvsTransform_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("motion plane") << QSize(640, 384);
        QTest::newRow("restored half") << QSize(768, 432);
        QTest::newRow("restored quarter") << QSize(384, 256);
        QTest::newRow("smallest") << QSize(32, 16);
        QTest::newRow("taller than wide") << QSize(96, 160);
    }

    // The same spectrum as cv::dft (to float precision), transposed and halved; the inverse
    // gives the plane back.
    void matchesOpenCvsTransform()
    {
        QFETCH(QSize, size);
        const cv::Mat plane = randomPlane({size.width(), size.height()}, 5);
        const RealFft2d fft(plane.size());
        cv::Mat spectrum, back;
        fft.forward(plane, spectrum);
        QCOMPARE(spectrum.type(), CV_32FC2);
        QCOMPARE(spectrum.rows, size.width() / 2 + 1);
        QCOMPARE(spectrum.cols, size.height());
        // Sums over up to 330 000 values of |x| <= 1: float rounding stays well under 0.05.
        QVERIFY2(largestDifferenceFromOpenCv(plane, spectrum) < 0.05,
                 qPrintable(QString::number(largestDifferenceFromOpenCv(plane, spectrum))));
        fft.inverse(spectrum, back);
        QVERIFY(cv::norm(back, plane, cv::NORM_INF) < 1e-4);
    }

    // A plane shorter than the transform stands for one with zero rows below (a kernel's plane
    // is zero below its rows): the same spectrum.
    void aShortPlaneHasZeroRowsBelow()
    {
        cv::Mat plane = randomPlane({384, 256}, 9);
        plane.rowRange(31, plane.rows).setTo(0);
        const RealFft2d fft(plane.size());
        cv::Mat expected, spectrum;
        fft.forward(plane, expected);
        fft.forward(plane.rowRange(0, 31), spectrum);
        QCOMPARE(cv::norm(spectrum, expected, cv::NORM_INF), 0.0);
    }

    // Only the rows asked for are transformed back (the cepstrum near the origin, the restored
    // image's part of the plane); they equal the whole inverse's, the rest are zero.
    void invertsOnlyTheRowsAskedFor()
    {
        const cv::Mat plane = randomPlane({640, 384}, 11);
        const RealFft2d fft(plane.size());
        cv::Mat spectrum, whole, part;
        fft.forward(plane, spectrum);
        fft.inverse(spectrum, whole);
        fft.inverse(spectrum, part, 32);
        QCOMPARE(cv::norm(part.rowRange(0, 32), whole.rowRange(0, 32), cv::NORM_INF), 0.0);
        QCOMPARE(cv::countNonZero(part.rowRange(32, part.rows)), 0);
    }

    // Each thread keeps one transform per size, made once.
    void forSizeMakesEachSizeOnce()
    {
        const RealFft2d &a = RealFft2d::forSize({640, 384});
        const RealFft2d &b = RealFft2d::forSize({768, 432});
        QVERIFY(&a != &b);
        QCOMPARE(&RealFft2d::forSize({640, 384}), &a);
        QCOMPARE(a.size(), cv::Size(640, 384));
    }
};

QTEST_APPLESS_MAIN(TestRealFft)
#include "tst_realfft.moc"
