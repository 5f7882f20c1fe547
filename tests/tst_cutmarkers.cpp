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
        // Right border at x = 639.
        QTest::newRow("a side inside, facing the camera")
            << std::vector<cv::Point2f>{{560, 160}, {700, 165}, {695, 300}, {558, 298}};
        QTest::newRow("a side inside, turned away (0.6 deep)")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}};
        QTest::newRow("a corner cut off")
            << std::vector<cv::Point2f>{{520, 140}, {640, 110}, {670, 230}, {550, 260}};
        QTest::newRow("bottom border, a side inside")
            << std::vector<cv::Point2f>{{300, 400}, {420, 405}, {418, 525}, {298, 522}};
        // Bottom border at y = 479: the sides cut by it run at a slant and are longer than the
        // side inside (seen from below and to the side).
        QTest::newRow("bottom border, slanted and deeper than wide")
            << std::vector<cv::Point2f>{{300, 390}, {380, 400}, {345, 494}, {265, 484}};
    }
    void theCutSquareIsCompleted()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        const cv::Mat image = test::markerInScene(121, corners);
        cv::Mat half;
        cv::resize(image, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        // The corners inside the image on the marker's; those past the border, which only the
        // visible parts of the sides place, within half a cell (the cells still read).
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
        QVERIFY2(best.inside <= 3.0 && best.all <= cell / 2,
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
