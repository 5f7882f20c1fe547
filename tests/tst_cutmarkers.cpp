#include "detection/arucoadapter.h"
#include "detection/cutmarkers.h"
#include "detection/quadrefine.h"
#include "testsupport.h"

#include <QTest>

#include <opencv2/imgproc.hpp>

using namespace markerlabel;

Q_DECLARE_METATYPE(std::vector<cv::Point2f>)

class TestCutMarkers : public QObject
{
    Q_OBJECT
private slots:
    // A marker cut by the border gives a square that, fitted to its visible edges, lies on the
    // marker: with one whole side inside, a corner cut off, or only a corner inside; facing the
    // camera or turned away (the side across the cut foreshortened).
    void theCutSquareIsCompleted_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        // How far a corner past the border may be, in cells. Where only one corner is inside,
        // the two hidden sides' lengths are guesses in steps (1.05 to 2 times the visible part):
        // a hidden corner may be off by more than a cell, and its cells still read
        // (tst_framedetector flags both frames).
        QTest::addColumn<double>("cells");
        // Right border at x = 639.
        QTest::newRow("a side inside, facing the camera")
            << std::vector<cv::Point2f>{{560, 160}, {700, 165}, {695, 300}, {558, 298}} << 0.5;
        QTest::newRow("a side inside, turned away (0.6 deep)")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}} << 0.5;
        QTest::newRow("a corner cut off")
            << std::vector<cv::Point2f>{{520, 140}, {640, 110}, {670, 230}, {550, 260}} << 0.5;
        QTest::newRow("bottom border, a side inside")
            << std::vector<cv::Point2f>{{300, 400}, {420, 405}, {418, 525}, {298, 522}} << 0.5;
        // Bottom border at y = 479: the sides cut by it run at a slant and are longer than the
        // side inside (seen from below and to the side).
        QTest::newRow("bottom border, slanted and deeper than wide")
            << std::vector<cv::Point2f>{{300, 390}, {380, 400}, {345, 494}, {265, 484}} << 0.5;
        // Bottom-left corner: only one corner inside, one side ending just past the left border
        // and the other running far past the bottom (camera-set seed 602, CAM_0004): the two
        // sides' lengths are guessed apart.
        QTest::newRow("a corner inside, one side far past the border")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << 1.5;
        // Left border: two corners cut off, the third on the border, so the outline inside is a
        // triangle (camera-set seed 601, CAM_0005, at twice its size).
        QTest::newRow("two corners cut off by one border")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << 1.5;
    }
    void theCutSquareIsCompleted()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        QFETCH(double, cells);
        const cv::Mat image = test::markerInScene(121, corners);
        cv::Mat half;
        cv::resize(image, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        // The corners inside the image on the marker's; those past the border, which only the
        // visible parts of the sides place, within `cells` cells.
        test::CornerErrors best;
        for (const aruco::Quad &q : cutmarkers::findCutSquares(half, 5)) {
            aruco::Quad full = q;
            for (cv::Point2f &p : full)
                p *= 2.0f;
            const test::CornerErrors errors = test::cornerErrors(
                quadrefine::refine(image, full), corners, cv::Rect(cv::Point(), image.size()));
            if (errors.all < best.all)
                best = errors;
        }
        const double cell = cv::norm(corners[1] - corners[0]) / 7;
        QVERIFY2(best.inside <= 3.0 && best.all <= cell * cells,
                 qPrintable(QStringLiteral("nearest square %1 px off inside, %2 px at most")
                                .arg(best.inside)
                                .arg(best.all)));
    }

    // Nothing touching the border, or dark things there that are no square: no cut square.
    void noSquareWithoutACutMarker()
    {
        const cv::Mat whole =
            test::markerInScene(121, {{300, 160}, {420, 165}, {418, 285}, {298, 282}});
        cv::Mat half;
        cv::resize(whole, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        QVERIFY(cutmarkers::findCutSquares(half, 5).empty());
        cv::Mat streaks = whole.clone();
        cv::line(streaks, {0, 400}, {200, 470}, cv::Scalar(20), 5);
        cv::circle(streaks, {640, 60}, 50, cv::Scalar(25), cv::FILLED, cv::LINE_AA);
        cv::resize(streaks, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        for (const aruco::Quad &q : cutmarkers::findCutSquares(half, 5))
            QVERIFY2(std::abs(q[0].y * 2 - 60) > 70, "a square completed from a disc");
    }
};

QTEST_GUILESS_MAIN(TestCutMarkers)
#include "tst_cutmarkers.moc"
