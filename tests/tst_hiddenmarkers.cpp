// The detector's stages for markers OpenCV never sees whole: cut by the image border or with a
// corner covered, read or flagged where they are, and dark squares that are no marker left alone.
#include "detectorfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestHiddenMarkers : public QObject, protected DetectorFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(false); }

    // Markers OpenCV cannot see at all: one with a corner covered (its outline has five sides)
    // and two cut by the border. The first is labelled (a soft read of its completed square, on
    // two images automatic, on one a suggestion) or at least flagged; the cut ones flag their
    // frame. None gives a wrong label.
    void markersOpenCvDropsAreFoundOrFlagged_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::addColumn<bool>("covered");
        QTest::addColumn<double>("motion"); // px, at 30 degrees
        QTest::addColumn<QString>("flag");
        QTest::newRow("a corner covered")
            << std::vector<cv::Point2f>{{250, 170}, {362, 178}, {355, 290}, {246, 284}} << true
            << 0.0 << QString();
        QTest::newRow("cut by the border, turned away")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}} << false
            << 0.0 << QStringLiteral("marker_cut");
        // Streaked: its square and cells show only on the restored image.
        QTest::newRow("cut by the border, turned away, motion-blurred")
            << std::vector<cv::Point2f>{{580, 150}, {664, 158}, {662, 300}, {578, 296}} << false
            << 18.0 << QStringLiteral("marker_cut");
        // In the top right corner, every cell of the code inside the image, the black frame past
        // both borders, slightly blurred (camera-set seed 4, CAM_0088, at half the frame's width):
        // a square with some cells outside fits no code there, the whole code reads clearly.
        QTest::newRow("only its black frame cut by two borders")
            << std::vector<cv::Point2f>{{568, 14}, {662, -2}, {671, 105}, {575, 103}} << false
            << 4.0 << QStringLiteral("marker_cut");
        // In the bottom-left corner, only one corner inside; one side ends just past the left
        // border, the other runs far past the bottom (camera-set seed 602, CAM_0004).
        QTest::newRow("a corner inside, one side far past the border")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << false << 0.0
            << QStringLiteral("marker_cut");
        // Two corners cut off by the left border, the third on it (seed 601, CAM_0005, twice
        // the size): the visible outline is a triangle.
        QTest::newRow("two corners cut off by one border")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << false << 0.0
            << QStringLiteral("marker_cut");
    }
    void markersOpenCvDropsAreFoundOrFlagged()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        QFETCH(bool, covered);
        QFETCH(double, motion);
        QFETCH(QString, flag);
        cv::Mat image = test::markerInScene(113, corners);
        if (motion > 0)
            blur::motion(image, motion, 30);
        if (covered) { // a light wedge over the top-left corner
            const cv::Point2f a = corners[0], centre = (corners[0] + corners[2]) * 0.5f;
            const std::vector<cv::Point> wedge{
                cv::Point(a + (a - centre) * 0.3f), cv::Point(a + (corners[1] - a) * 0.45f),
                cv::Point(a + (centre - a) * 0.4f), cv::Point(a + (corners[3] - a) * 0.45f)};
            cv::fillConvexPoly(image, wedge, cv::Scalar(190), cv::LINE_AA);
        }
        const QString file =
            m_dir.filePath(QStringLiteral("dropped-%1.png")
                               .arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection plain =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QVERIFY2(plain.labels.isEmpty(), "OpenCV reads the marker: the case is not tested");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        for (const Label &l : d.labels)
            QCOMPARE(l.markerId, 113);
        // Every reason with a place marks it, on the marker: the person sees where to look.
        const auto hintOnMarker = [&](const QString &reason) {
            return hasHintOn(d, reason, corners);
        };
        if (covered) {
            QVERIFY2(!d.labels.isEmpty() || d.flags.contains("rejected_candidates"),
                     qPrintable(d.flags.join(u',')));
            QCOMPARE(d.flags.contains("needs_review"),
                     d.labels.isEmpty() || d.labels.first().status != LabelStatus::Auto);
            QCOMPARE(hintOnMarker("rejected_candidates"), d.flags.contains("rejected_candidates"));
        } else {
            QVERIFY2(d.flags.contains(flag), qPrintable(d.flags.join(u',')));
            QVERIFY(d.flags.contains("needs_review"));
            QVERIFY(hintOnMarker(flag));
        }
        for (const ReviewHint &h : d.hints)
            QVERIFY2(d.flags.contains(h.reason), qPrintable(h.reason)); // no hint without its flag
    }

    // A small marker a fifth past the left border, over a photograph (as on camera-set seed 9,
    // CAM_0001): the fit to its visible edges can put the hidden side on a cell edge inside,
    // where the visible cells read as no code; the square guessed a few depths across the cut
    // reads, and flags the frame.
    void aCutMarkerFlagsItsFrameWhereverTheFitPutsItsHiddenSide_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<QString>("photo"); // empty: the plain scene
        const std::vector<cv::Point2f> corners{
            {-11.12f, 222.13f}, {30.47f, 216.28f}, {36.32f, 257.87f}, {-5.27f, 263.72f}};
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::newRow("121 over a building")
            << 121 << QStringLiteral("/usr/share/doc/opencv-doc/examples/data/building.jpg")
            << corners;
        QTest::newRow("113 in the plain scene") << 113 << QString() << corners;
    }
    void aCutMarkerFlagsItsFrameWhereverTheFitPutsItsHiddenSide()
    {
        QFETCH(int, id);
        QFETCH(QString, photo);
        QFETCH(std::vector<cv::Point2f>, corners);
        // (opencv-doc, which scripts/install-deps.sh installs, holds the photograph.)
        const cv::Mat image = photo.isEmpty() ? test::markerInScene(id, corners)
                                              : test::markersOnPhoto({{id, corners}}, photo);
        QVERIFY2(!image.empty(), qPrintable(photo));
        const QString file = m_dir.filePath(QStringLiteral("cut-%1.png").arg(id));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY2(d.flags.contains("marker_cut"), qPrintable(d.flags.join(u',')));
        QVERIFY(hasHintOn(d, "marker_cut", corners));
        QVERIFY(d.labels.isEmpty());
    }

    // A marker with a corner covered (a cable, a gripper) in a colour of the scene, beside one
    // OpenCV reads. A mid-grey cover leaves enough cells to read it. A light cover reaching far
    // in defeats decoding of the whole square, but the cells outside the corner read as a
    // whitelisted code and flag the frame where the marker is (`marker_covered`, unless another
    // reason already points there). A foreign marker or a printed dark square with a corner
    // covered flags nothing.
    void aCoveredMarkerIsReadOrFlagged_data()
    {
        QTest::addColumn<int>("id"); // -1: a flat dark square
        QTest::addColumn<int>("grey");
        QTest::addColumn<float>("reach"); // along the sides, as the camera set's covers
        // The side of a small foreign marker printed on the cover (0: none): OpenCV reads it,
        // too small to keep, inside the covered marker's place (camera-set seed 9, CAM_0067:
        // the cover and a light cell read as ID 1023), and the place is still searched.
        QTest::addColumn<int>("blob");
        QTest::addColumn<QString>("expected"); // "read", "flagged" or "nothing"
        QTest::newRow("mid-grey cover") << 113 << 110 << 0.5f << 0 << QStringLiteral("read");
        QTest::newRow("light cover reaching far")
            << 131 << 200 << 0.6f << 0 << QStringLiteral("flagged");
        QTest::newRow("another light cover reaching far")
            << 242 << 215 << 0.6f << 0 << QStringLiteral("flagged");
        QTest::newRow("light cover, a small read on it")
            << 131 << 200 << 0.6f << 10 << QStringLiteral("flagged");
        QTest::newRow("foreign marker") << 5 << 200 << 0.6f << 0 << QStringLiteral("nothing");
        QTest::newRow("dark square, no cells")
            << -1 << 200 << 0.6f << 0 << QStringLiteral("nothing");
    }
    void aCoveredMarkerIsReadOrFlagged()
    {
        QFETCH(int, id);
        QFETCH(int, grey);
        QFETCH(float, reach);
        QFETCH(int, blob);
        QFETCH(QString, expected);
        const std::vector<cv::Point2f> corners{{150, 160}, {262, 170}, {255, 282}, {144, 274}},
            read{{420, 200}, {540, 205}, {535, 325}, {415, 320}};
        using Markers = std::vector<std::pair<int, std::vector<cv::Point2f>>>;
        cv::Mat image = test::markersInScene(id >= 0 ? Markers{{id, corners}, {101, read}}
                                                     : Markers{{101, read}});
        if (id < 0) { // a dark square on a light plate, no cells
            const cv::Point2f c = (corners[0] + corners[2]) * 0.5f;
            std::vector<cv::Point> plate, square;
            for (const cv::Point2f &p : corners)
                plate.emplace_back(c + (p - c) * 1.3f), square.emplace_back(p);
            cv::fillConvexPoly(image, plate, cv::Scalar(215), cv::LINE_AA);
            cv::fillConvexPoly(image, square, cv::Scalar(40), cv::LINE_AA);
        }
        const cv::Point2f a = corners[1], centre = (corners[0] + corners[2]) * 0.5f;
        const std::vector<cv::Point> cover{
            cv::Point(a + (a - centre) * 0.3f),
            cv::Point(a + (corners[2] - a) * reach + (a - centre) * 0.15f),
            cv::Point(a + (centre - a) * (reach * 0.9f)),
            cv::Point(a + (corners[0] - a) * reach + (a - centre) * 0.15f)};
        cv::fillConvexPoly(image, cover, cv::Scalar(grey), cv::LINE_AA);
        if (blob > 0) {
            const cv::Point2f at = a + (centre - a) * 0.25f;
            cv::Mat small = aruco::renderMarker(
                *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL")), 0, blob);
            small = small * (205.0 / 255.0) + 25;
            small.copyTo(image(cv::Rect(int(at.x) - blob / 2, int(at.y) - blob / 2, blob, blob)));
        }
        const QString file =
            m_dir.filePath(QStringLiteral("covered-%1.png")
                               .arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection plain =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QStringList labels;
        for (const Label &l : plain.labels)
            labels << QString::number(l.markerId);
        QVERIFY2(labels == QStringList{"101"}, "OpenCV reads the covered marker: not tested");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        labels.clear();
        for (const Label &l : d.labels)
            labels << QString::number(l.markerId) + u':' + l.pass;
        const bool covered = std::any_of(d.labels.cbegin(), d.labels.cend(),
                                         [&](const Label &l) { return l.markerId == id; });
        QCOMPARE(labels.size(), covered ? 2 : 1); // 101 and, if any, the right ID
        QCOMPARE(covered, expected == QLatin1String("read"));
        // Flagged: a reason placed on the marker, `marker_covered` where nothing else flags it.
        const bool otherReason =
            std::any_of(d.hints.cbegin(), d.hints.cend(), [&](const ReviewHint &h) {
                return h.reason != QLatin1String("marker_covered") &&
                       hasHintOn(d, h.reason, corners);
            });
        const bool flagged = expected == QLatin1String("flagged");
        QVERIFY2((hasHintOn(d, "marker_covered", corners) || otherReason) == flagged,
                 qPrintable(d.flags.join(u',')));
        QVERIFY2(d.flags.contains("marker_covered") == (flagged && !otherReason),
                 qPrintable(d.flags.join(u',')));
        // A read on one image only is a suggestion, which is a reason for review.
        const bool suggested = std::any_of(d.labels.cbegin(), d.labels.cend(), [](const Label &l) {
            return l.status == LabelStatus::Suggested;
        });
        QCOMPARE(d.flags.contains("needs_review"), flagged || suggested);
    }

    // A flat dark square on a light plate, cut by the border where a marker would be (a shadow,
    // a window, a dark sign), next to a marker that is read: no cell pattern, so no marker_cut,
    // and the frame stays out of the review queue. (With few cells inside, noise on a flat
    // region fits some code by chance.)
    void aFlatDarkSquareAtTheBorderIsNoCutMarker_data()
    {
        QTest::addColumn<std::vector<cv::Point2f>>("corners");
        QTest::addColumn<double>("motion"); // px, at 30 degrees: searched on the restored image
        const std::vector<cv::Point2f> sideInside{{580, 150}, {664, 158}, {662, 300}, {578, 296}};
        QTest::newRow("a side inside") << sideInside << 0.0;
        QTest::newRow("a corner inside, one side far past the border")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << 0.0;
        QTest::newRow("two corners cut off by one border")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << 0.0;
        QTest::newRow("a side inside, streaked 24 px") << sideInside << 24.0;
        // Blurred frames: their cut squares count without a code that fits, on their outline,
        // ring and cells alone.
        QTest::newRow("a side inside, streaked 12 px") << sideInside << 12.0;
        QTest::newRow("a corner inside, one side far past the border, streaked 12 px")
            << std::vector<cv::Point2f>{{-3, 360}, {92, 392}, {45, 537}, {-52, 507}} << 12.0;
        QTest::newRow("two corners cut off by one border, streaked 12 px")
            << std::vector<cv::Point2f>{{-32, 200}, {64, 244}, {4, 352}, {-84, 292}} << 12.0;
    }
    void aFlatDarkSquareAtTheBorderIsNoCutMarker()
    {
        QFETCH(std::vector<cv::Point2f>, corners);
        QFETCH(double, motion);
        cv::Mat image = test::flatSquareInScene(corners);
        const cv::Mat read = test::imageWithMarker(102, 110, 0, 0, 150, 150);
        read.copyTo(image(cv::Rect(250, 60, 150, 150)));
        if (motion > 0)
            blur::motion(image, motion, 30);
        const QString file = m_dir.filePath(
            QStringLiteral("flat-%1.png").arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QCOMPARE(d.labels.size(), 1);
        QCOMPARE(d.labels.first().markerId, 102);
        QVERIFY2(!d.flags.contains("marker_cut"), qPrintable(d.flags.join(u',')));
        QVERIFY2(!d.flags.contains("needs_review"), qPrintable(d.flags.join(u',')));
    }

    // A streaked marker cut by the border next to one that is read: the cut square is found on
    // the restored half image, where ringing brightens its border cells and darkens its margin,
    // so its rings separate less than on a sharp frame. Each row fails at the sharp frame's
    // separation (0.6).
    void aStreakedCutMarkerBesideAReadOneFlagsItsFrame_data()
    {
        QTest::addColumn<float>("left");
        QTest::addColumn<int>("side");
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::newRow("84 px, two thirds inside, streak 30 px at 30°")
            << 580.f << 84 << 30.0 << 30.0;
        QTest::newRow("60 px, two thirds inside, streak 24 px at 100°")
            << 600.f << 60 << 24.0 << 100.0;
        QTest::newRow("110 px, a third inside, streak 30 px at 30°")
            << 600.f << 110 << 30.0 << 30.0;
    }
    void aStreakedCutMarkerBesideAReadOneFlagsItsFrame()
    {
        QFETCH(float, left);
        QFETCH(int, side);
        QFETCH(double, motion);
        QFETCH(double, angle);
        const float s = float(side);
        const std::vector<cv::Point2f> cut{
            {left, 150}, {left + s, 158}, {left + s - 2, 152 + s}, {left - 2, 146 + s}};
        cv::Mat image = test::markersInScene(
            {{113, cut}, {201, {{100, 100}, {240, 104}, {238, 244}, {98, 240}}}});
        blur::motion(image, motion, angle);
        const QString file = m_dir.filePath(
            QStringLiteral("cut-%1.png").arg(QString(QTest::currentDataTag()).replace(' ', '-')));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QCOMPARE(d.labels.size(), 1);
        QCOMPARE(d.labels.first().markerId, 201);
        QCOMPARE(d.labels.first().status, LabelStatus::Auto);
        QVERIFY2(d.flags.contains(QLatin1String(flag::NeedsReview)),
                 qPrintable(d.flags.join(u',')));
        QVERIFY2(hasHintOn(d, QLatin1String(flag::MarkerCut), cut), qPrintable(d.flags.join(u',')));
    }
};

QTEST_GUILESS_MAIN(TestHiddenMarkers)
#include "tst_hiddenmarkers.moc"
