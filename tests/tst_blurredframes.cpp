// The detector's stages for blurred frames: what is restored and when, reads of a restored image
// checked on the frame, soft decoding that never takes a foreign marker for one of the set, and
// the flags where a blurred marker stays unread.
#include "detectorfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestBlurredFrames : public QObject, protected DetectorFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(true); }

    // Blur alone never puts a frame in the review queue: a blurred frame whose markers were all
    // read is a hard example, marked `blurred`. (Demo frames, robust passes.)
    void aBlurredFrameReadInFullIsAHardExample()
    {
        auto robust = detectorFor(*MarkerSet::preset("rcll"), "robust");
        int complete = 0, queued = 0, markedBlurred = 0;
        for (const DemoFrame &frame : m_demo) {
            if (frame.condition != QLatin1String("motion") &&
                frame.condition != QLatin1String("defocus"))
                continue;
            const FrameDetection d =
                robust->detectFile(1, QDir(m_dir.filePath("demo")).filePath(frame.file));
            bool all = true;
            for (const DemoMarker &m : frame.markers)
                all &= !m.whitelisted ||
                       std::any_of(d.labels.cbegin(), d.labels.cend(), [&](const Label &l) {
                           return l.status == LabelStatus::Auto && l.markerId == m.id &&
                                  iou(l.box, boundingBox(m.corners)) >= 0.5;
                       });
            if (!all || frame.markers.isEmpty())
                continue;
            ++complete;
            queued += d.flags.contains(QLatin1String(flag::NeedsReview));
            markedBlurred += d.flags.contains(QLatin1String(flag::Blurred));
            QVERIFY2(!d.flags.contains(QLatin1String(flag::LowSharpness)), qPrintable(frame.file));
        }
        qInfo("%d blurred frames read in full: %d in the review queue, %d marked blurred", complete,
              queued, markedBlurred);
        QVERIFY(complete >= 10);
        QVERIFY2(queued * 10 <= complete, "at most one in ten (for another reason than blur)");
        QVERIFY2(markedBlurred * 10 >= complete * 9, "nine in ten are marked blurred");
    }

    void anUnreadableBlurredFrameIsQueued_data()
    {
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("queued");
        QTest::newRow("sharp") << 0.0 << 0.0 << 0.0 << false;
        QTest::newRow("motion 30 px at 0°") << 30.0 << 0.0 << 0.0 << true;
        QTest::newRow("motion 24 px at 60°") << 24.0 << 60.0 << 0.0 << true;
        QTest::newRow("defocus 8") << 0.0 << 0.0 << 8.0 << true;
    }

    // A real outdoor photo (its one marker, ID 100, is outside the RCLL set): sharp, nothing of
    // the set is there and the frame is clean; blurred past reading, nothing can be concluded,
    // so it is queued and the reason names the blur.
    void anUnreadableBlurredFrameIsQueued()
    {
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, queued);
        cv::Mat image =
            cv::imread(QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg").toStdString(),
                       cv::IMREAD_COLOR);
        QVERIFY(!image.empty());
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        const QString file = m_dir.filePath("outdoor.png");
        QVERIFY(cv::imwrite(file.toStdString(), image));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY(d.ok);
        QCOMPARE(d.flags.contains(QLatin1String(flag::NeedsReview)), queued);
        QCOMPARE(d.flags.contains(QLatin1String(flag::UnreadableBlur)), queued);
        QCOMPARE(d.flags.contains(QLatin1String(flag::Blurred)), queued);
    }

    // A marker with a covered corner beside one OpenCV reads, on a photograph: soft decoding reads
    // it on the images the frame gives. Only a blurred frame is restored for that (deconvolution),
    // a sharp one whose reads are sharp is not (its restorations would only ring its textures).
    void onlyABlurredFrameIsRestored_data()
    {
        QTest::addColumn<double>("motion"); // px, at 30 degrees
        QTest::addColumn<bool>("restored");
        QTest::newRow("sharp") << 0.0 << false;
        QTest::newRow("streaked 9 px") << 9.0 << true;
    }
    void onlyABlurredFrameIsRestored()
    {
        QFETCH(double, motion);
        QFETCH(bool, restored);
        const std::vector<cv::Point2f> covered{{250, 170}, {362, 178}, {355, 290}, {246, 284}};
        cv::Mat image = test::markersOnPhoto(
            {{113, covered}, {101, {{430, 160}, {590, 165}, {586, 320}, {428, 318}}}},
            QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg"));
        QVERIFY(!image.empty());
        const cv::Point2f a = covered[0], centre = (covered[0] + covered[2]) * 0.5f;
        const std::vector<cv::Point> wedge{
            cv::Point(a + (a - centre) * 0.3f), cv::Point(a + (covered[1] - a) * 0.45f),
            cv::Point(a + (centre - a) * 0.4f), cv::Point(a + (covered[3] - a) * 0.45f)};
        cv::fillConvexPoly(image, wedge, cv::Scalar(190), cv::LINE_AA);
        if (motion > 0)
            blur::motion(image, motion, 30);
        const QString file = m_dir.filePath(QStringLiteral("restored-or-not-%1.png").arg(motion));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QStringList passes;
        for (const Label &l : d.labels)
            passes << QString::number(l.markerId) + u':' + l.pass;
        const auto labelOf = [&](int id) {
            return std::find_if(d.labels.cbegin(), d.labels.cend(),
                                [id](const Label &l) { return l.markerId == id; });
        };
        QVERIFY2(labelOf(101) != d.labels.cend() && labelOf(113) != d.labels.cend(),
                 qPrintable(passes.join(u' ')));
        QCOMPARE(d.flags.contains("blurred"), restored);
        // The covered marker is read on every image there is: restored ones only if restored.
        const QString read = labelOf(113)->pass;
        QVERIFY2(read.contains("soft_full"), qPrintable(read));
        QVERIFY2(read.contains("deblurred") == restored, qPrintable(passes.join(u' ')));
    }

    // A streaked marker OpenCV reads only on the restored half image (too small for the quarter,
    // too streaked for the frame): the frame itself restored around it, at full size, is the
    // second image, and its cells must read the same ID clearly. Then the label is automatic and
    // the frame a hard example; a foreign marker there is read as no marker of the set.
    void aRestoredReadIsCheckedOnTheFrameRestored_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<int>("side");
        QTest::addColumn<bool>("automatic");
        QTest::newRow("44 px, streak 16 px") << 113 << 44 << true;
        QTest::newRow("60 px, streak 16 px") << 113 << 60 << true;
        QTest::newRow("a foreign marker, 44 px") << 555 << 44 << false;
    }
    void aRestoredReadIsCheckedOnTheFrameRestored()
    {
        QFETCH(int, id);
        QFETCH(int, side);
        QFETCH(bool, automatic);
        const float x = 300, y = 200, s = float(side);
        cv::Mat image = test::markerInScene(
            id, {{x, y}, {x + s, y + 2}, {x + s - 2, y + s}, {x - 1, y + s - 1}});
        blur::motion(image, 16, 0);
        const QString file = m_dir.filePath(QStringLiteral("restored-%1-%2.png").arg(id).arg(side));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        if (!automatic) {
            QVERIFY2(d.labels.isEmpty(), qPrintable(d.labels.value(0).pass));
            return;
        }
        QCOMPARE(d.labels.size(), 1);
        const Label &l = d.labels.first();
        QCOMPARE(l.markerId, id);
        QVERIFY2(l.pass.startsWith("deblurred_half+") && l.pass.contains("soft_deblurred_full"),
                 qPrintable(l.pass));
        QCOMPARE(l.status, LabelStatus::Auto);
        QVERIFY2(!d.flags.contains("needs_review"), qPrintable(d.flags.join(u',')));
        QVERIFY(d.flags.contains("blurred"));
    }

    // Markers of the same dictionary outside the whitelist, motion-blurred: whatever pass reads
    // them (OpenCV's, or soft decoding against every code of the dictionary, see
    // tst_codescorer), no whitelisted ID is made up; a whitelisted marker under the same blur is
    // read.
    void blurredForeignMarkersAreNotReadAsWhitelisted_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<bool>("whitelisted");
        for (int id : {7, 300, 555, 1000})
            QTest::addRow("foreign %d", id) << id << false;
        QTest::newRow("RCLL 113") << 113 << true;
    }
    void blurredForeignMarkersAreNotReadAsWhitelisted()
    {
        QFETCH(int, id);
        QFETCH(bool, whitelisted);
        int labelled = 0, right = 0;
        for (double angle : {0.0, 35.0, 80.0, 125.0}) {
            cv::Mat image = test::imageWithMarker(id, 110, 260, 150);
            blur::motion(image, 13, angle);
            const QString file =
                m_dir.filePath(QStringLiteral("foreign-%1-%2.png").arg(id).arg(angle));
            QVERIFY(cv::imwrite(file.toStdString(), image));
            const FrameDetection d =
                detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
            for (const Label &l : d.labels) {
                ++labelled;
                right += l.markerId == id;
            }
        }
        if (whitelisted)
            QVERIFY(right >= 3);
        else
            QCOMPARE(labelled, 0);
    }

    // A small marker next to a large one OpenCV reads, blurred alike: nothing says the frame is
    // unreadable, so only evidence at the small marker can label it or flag the frame.
    // - Streaked: restored at half size its outline is ragged (ringing, its own light cells) and
    //   OpenCV's polygon test drops it; a rectangle fitted to the restored dark region is read
    //   or is evidence.
    // - Defocused: the streak's deconvolution leaves a disc's blur; the disc's undoes it.
    // Each row fails without its part: the first three without the restored rectangles, the
    // next three without the disc, the last two where a one-image read does not wait.
    void aSmallBlurredMarkerBesideAReadOneIsFoundOrFlagged_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<double>("motion");
        QTest::addColumn<double>("angle");
        QTest::addColumn<double>("defocus");
        QTest::addColumn<bool>("labelled"); // else labelled or flagged at the marker
        QTest::newRow("32 px, streak 12 px at 35°") << 32 << 12.0 << 35.0 << 0.0 << true;
        QTest::newRow("36 px, streak 24 px at 120°") << 36 << 24.0 << 120.0 << 0.0 << true;
        QTest::newRow("28 px, streak 24 px at 0°") << 28 << 24.0 << 0.0 << 0.0 << false;
        QTest::newRow("44 px, defocus 7") << 44 << 0.0 << 0.0 << 7.0 << true;
        QTest::newRow("40 px, defocus 6") << 40 << 0.0 << 0.0 << 6.0 << false;
        QTest::newRow("36 px, defocus 6") << 36 << 0.0 << 0.0 << 6.0 << false;
        // OpenCV reads it on one restored image only; soft decoding reads it on three (or two):
        // one image's read waits for soft decoding before it is a suggestion.
        QTest::newRow("44 px, streak 12 px at 35°, read once") << 44 << 12.0 << 35.0 << 0.0 << true;
        QTest::newRow("36 px, defocus 4, read once") << 36 << 0.0 << 0.0 << 4.0 << true;
    }
    void aSmallBlurredMarkerBesideAReadOneIsFoundOrFlagged()
    {
        QFETCH(int, side);
        QFETCH(double, motion);
        QFETCH(double, angle);
        QFETCH(double, defocus);
        QFETCH(bool, labelled);
        const auto square = [](float x, float y, float s) {
            return std::vector<cv::Point2f>{
                {x, y}, {x + s, y + 3}, {x + s - 3, y + s}, {x - 1, y + s - 1}};
        };
        const std::vector<cv::Point2f> small = square(400, 250, float(side));
        cv::Mat image = test::markersInScene({{113, square(80, 80, 140)}, {201, small}});
        if (motion > 0)
            blur::motion(image, motion, angle);
        if (defocus > 0)
            blur::defocus(image, defocus);
        const QString file =
            m_dir.filePath(QStringLiteral("small-%1-%2-%3.png").arg(side).arg(motion).arg(defocus));
        test::writeBytes(file, test::encode(image, ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QVERIFY(d.ok);
        Corners truth;
        for (int i = 0; i < 4; ++i)
            truth[i] = QPointF(small[size_t(i)].x, small[size_t(i)].y);
        const QRectF smallBox = boundingBox(truth);
        const QString said = d.flags.join(u',') + QStringLiteral("; ") + [&] {
            QStringList l;
            for (const Label &label : d.labels)
                l << QStringLiteral("%1 %2").arg(label.markerId).arg(label.pass);
            return l.join(u',');
        }();
        bool big = false, smallAuto = false, smallSuggested = false;
        for (const Label &l : d.labels) {
            const bool atSmall = iou(l.box, smallBox) >= 0.5;
            QVERIFY2(l.markerId == (atSmall ? 201 : 113), qPrintable(said)); // never a wrong ID
            big |= !atSmall && l.status == LabelStatus::Auto;
            smallAuto |= atSmall && l.status == LabelStatus::Auto;
            smallSuggested |= atSmall && l.status == LabelStatus::Suggested;
        }
        QVERIFY2(big, qPrintable(said));
        if (labelled) {
            QVERIFY2(smallAuto, qPrintable(said));
            QVERIFY2(!d.flags.contains(QLatin1String(flag::NeedsReview)), qPrintable(said));
            return;
        }
        if (smallAuto)
            return; // found: better than flagged
        bool hinted = smallSuggested;
        for (const ReviewHint &h : d.hints)
            hinted |= smallBox.intersects(boundingBox(h.corners));
        QVERIFY2(d.flags.contains(QLatin1String(flag::NeedsReview)), qPrintable(said));
        QVERIFY2(hinted, qPrintable(said)); // pointing at the small marker
    }
};

QTEST_GUILESS_MAIN(TestBlurredFrames)
#include "tst_blurredframes.moc"
