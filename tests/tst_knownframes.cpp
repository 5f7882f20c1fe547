// Regressions of known frames: camera-set stills, pinned by seed and still, on which a rule of
// the detector was chosen or which it once got wrong. Each row names the frame and what must
// hold on it. These seeds are validation data, not test data: the detector's test range is
// rendered afresh by scripts/detection-test-range.sh and never looked at frame by frame.
#include "detectorfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

namespace {
// Every row: the seed and still of a camera-set frame, the marker's ID and the flag that
// must point at it.
void knownFrameColumns()
{
    QTest::addColumn<int>("seed");
    QTest::addColumn<int>("still");
    QTest::addColumn<int>("id");
    QTest::addColumn<QString>("reason");
}
} // namespace

class TestKnownFrames : public QObject, protected DetectorFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(false); }

    // Camera-set stills where a blurred marker is read by no pass, and the frame is flagged
    // there all the same (and nothing is labelled with a wrong ID):
    // - its cells fit a whitelisted code about as well as the best code of the dictionary,
    //   without the lead soft decoding needs (`rejected_candidates`);
    // - cut by the border, it shows a strong outline, every visible border cell darker than
    //   every margin cell, and light and dark cells inside, but its few smeared cells fit no code
    //   clearly (`marker_cut`).
    void aBlurredMarkerNoPassReadsFlagsItsFrameThere_data()
    {
        knownFrameColumns();
        const QString fits = QStringLiteral("rejected_candidates"),
                      cut = QStringLiteral("marker_cut");
        QTest::newRow("seed 5, 111 streaked 17 px") << 5 << 29 << 111 << fits;
        QTest::newRow("seed 9, 212 streaked 26 px") << 9 << 13 << 212 << fits;
        QTest::newRow("seed 12, 121 partly covered, streaked 19 px") << 12 << 10 << 121 << fits;
        // Its square is found on the restored quarter image only.
        QTest::newRow("seed 103, 114 partly covered, streaked") << 103 << 31 << 114 << fits;
        QTest::newRow("seed 803, 204 cut, streaked") << 803 << 8 << 204 << cut;
        QTest::newRow("seed 603, 212 cut, defocused") << 603 << 34 << 212 << cut;
    }
    void aBlurredMarkerNoPassReadsFlagsItsFrameThere()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        QFETCH(QString, reason);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        QVERIFY2(frame.condition == QLatin1String("motion") ||
                     frame.condition == QLatin1String("defocus"),
                 qPrintable(frame.condition));
        const DemoMarker *marker = markerOf(frame, id);
        QVERIFY(marker);
        verifyUnreadAndFlaggedThere(frame, file, *marker, reason);
    }

    // Camera-set stills with a marker partly hidden, flagged where the marker is:
    // - a cover in a grey of the scene reaches past the marker's light margin, so the marker's
    //   dark outline runs on into the scene's: `marker_covered`, found among the clearly dark
    //   regions only (validation seeds 402 and 1203, sharp; tuning seed 12, streaked);
    // - a marker cut by the border whose visible cells fit no code, because no square completed
    //   from what is inside reaches its hidden corners (validation seed 1201: a sharp 166 px marker
    //   with one corner inside and a third of one side; validation seed 101: a defocused one): a
    //   clearly printed frame around light and dark cells still gives `marker_cut` (without that
    //   rule both rows are left unflagged).
    void aPartlyHiddenMarkerInACameraStillFlagsItsFrame_data()
    {
        knownFrameColumns();
        const QString covered = QStringLiteral("marker_covered"),
                      cut = QStringLiteral("marker_cut");
        QTest::newRow("seed 402, 202 covered, sharp, 67 px") << 402 << 26 << 202 << covered;
        QTest::newRow("seed 1203, 203 covered, sharp, 37 px") << 1203 << 23 << 203 << covered;
        QTest::newRow("seed 12, 104 covered, streaked, 119 px") << 12 << 28 << 104 << covered;
        QTest::newRow("seed 1201, 141 cut, sharp, a corner inside") << 1201 << 86 << 141 << cut;
        QTest::newRow("seed 101, 131 cut, defocused") << 101 << 75 << 131 << cut;
    }
    void aPartlyHiddenMarkerInACameraStillFlagsItsFrame()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        QFETCH(QString, reason);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        // (Seed 1201's still holds a second 141, whole and read: the cut one is the one tested.)
        const bool cut = reason == QLatin1String("marker_cut");
        const DemoMarker *marker =
            markerOf(frame, id, [&](const DemoMarker &m) { return cut ? m.cut : m.occluded; });
        QVERIFY(marker);
        verifyUnreadAndFlaggedThere(frame, file, *marker, reason);
    }
};

QTEST_GUILESS_MAIN(TestKnownFrames)
#include "tst_knownframes.moc"
