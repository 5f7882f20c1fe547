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

    // A fitted cut square whose hidden side sits at the wrong depth (the fit has no edge of its
    // own to put it on): the guesses keep the visible side and the two sides' directions, and
    // move the hidden side from 0.75 to 1.35 times the visible side's length across, in steps
    // of 0.1 (0.7 of a cell). One of them lies within 0.4 of a cell of the marker. Without exactly
    // one side wholly past the border there is nothing to guess.
    void theHiddenSideIsGuessedAtSeveralDepths_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("marker");
        QTest::addColumn<std::vector<cv::Point2f>>("fitted"); // the hidden side too shallow
        QTest::addColumn<int>("guesses");
        // Image 640x480. Left border: the marker a fifth past it, fitted 80 % as deep (camera-set
        // seed 9, CAM_0001, at twice its size).
        QTest::newRow("left border, a fifth past it")
            << std::vector<cv::Point2f>{{-24, 200}, {60, 202}, {68, 284}, {-16, 302}}
            << std::vector<cv::Point2f>{{-7, 200}, {60, 202}, {68, 284}, {-1, 298}} << 7;
        // Bottom border, turned away: the sides to the border slant, the hidden side 1.2 deep.
        QTest::newRow("bottom border, slanted, deeper than wide")
            << std::vector<cv::Point2f>{{300, 400}, {380, 410}, {370, 506}, {290, 496}}
            << std::vector<cv::Point2f>{{300, 400}, {380, 410}, {371.5f, 491.6f}, {291.5f, 481.6f}}
            << 7;
        QTest::newRow("all inside")
            << std::vector<cv::Point2f>{}
            << std::vector<cv::Point2f>{{300, 160}, {420, 165}, {418, 285}, {298, 282}} << 0;
        QTest::newRow("one corner past the border")
            << std::vector<cv::Point2f>{}
            << std::vector<cv::Point2f>{{580, 150}, {645, 150}, {630, 230}, {580, 230}} << 0;
        QTest::newRow("two sides past the borders (a corner inside)")
            << std::vector<cv::Point2f>{}
            << std::vector<cv::Point2f>{{-40, 400}, {40, 400}, {40, 520}, {-40, 520}} << 0;
    }
    void theHiddenSideIsGuessedAtSeveralDepths()
    {
        QFETCH(std::vector<cv::Point2f>, marker);
        QFETCH(std::vector<cv::Point2f>, fitted);
        QFETCH(int, guesses);
        const cv::Size size(640, 480);
        const std::vector<aruco::Quad> found = cutmarkers::depthGuesses(fitted, size);
        QCOMPARE(int(found.size()), guesses);
        if (guesses == 0)
            return;
        const auto inside = [&](cv::Point2f p) {
            return p.x >= 0 && p.y >= 0 && p.x <= size.width - 1 && p.y <= size.height - 1;
        };
        const auto unit = [](cv::Point2f v) { return v * float(1.0 / cv::norm(v)); };
        double nearest = 1e9;
        for (const aruco::Quad &q : found) {
            for (size_t k = 0; k < 4; ++k) {
                if (inside(fitted[k])) { // the visible corners stay
                    QCOMPARE(q[k].x, fitted[k].x);
                    QCOMPARE(q[k].y, fitted[k].y);
                } else { // a hidden corner moves along its side's direction
                    const size_t neighbour =
                        inside(fitted[(k + 1) % 4]) ? (k + 1) % 4 : (k + 3) % 4;
                    const cv::Point2f was = unit(fitted[k] - fitted[neighbour]),
                                      now = unit(q[k] - q[neighbour]);
                    QVERIFY(was.dot(now) > 0.9999f);
                }
            }
            double worst = 0;
            for (size_t k = 0; k < 4; ++k)
                worst = std::max(worst, cv::norm(q[k] - marker[k]));
            nearest = std::min(nearest, worst);
        }
        const double cell = cv::norm(marker[1] - marker[0]) / 7;
        QVERIFY2(
            nearest <= cell / 3,
            qPrintable(
                QStringLiteral("nearest guess %1 px off, a cell is %2 px").arg(nearest).arg(cell)));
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
