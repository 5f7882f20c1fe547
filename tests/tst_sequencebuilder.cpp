#include "review/sequencebuilder.h"

#include <QRandomGenerator>
#include <QTest>

using namespace markerlabel;

namespace {
// A smooth 32 x 18 "scene" seen through a window shifted by `shift` pixels.
QByteArray view(quint32 seed, int shift)
{
    QRandomGenerator rng(seed);
    double phase[4];
    for (double &p : phase)
        p = rng.bounded(6.28);
    QByteArray bytes(32 * 18, '\0');
    for (int y = 0; y < 18; ++y)
        for (int x = 0; x < 32; ++x)
            bytes[y * 32 + x] = char(std::lround(
                128 + 60 * std::sin((x + shift) * 0.25 + phase[0]) * std::cos(y * 0.3 + phase[1]) +
                40 * std::sin((x + shift) * 0.11 + y * 0.17 + phase[2])));
    return bytes;
}
} // namespace

class TestSequenceBuilder : public QObject
{
    Q_OBJECT
private slots:
    void similarity_data()
    {
        QTest::addColumn<QByteArray>("a");
        QTest::addColumn<QByteArray>("b");
        QTest::addColumn<bool>("continuous");
        QTest::newRow("same") << view(1, 0) << view(1, 0) << true;
        QTest::newRow("panned by 2 px") << view(1, 0) << view(1, 2) << true;
        QTest::newRow("other scene") << view(1, 0) << view(2, 0) << false;
        QTest::newRow("another scene") << view(3, 0) << view(4, 5) << false;
    }
    void similarity()
    {
        QFETCH(QByteArray, a);
        QFETCH(QByteArray, b);
        QFETCH(bool, continuous);
        QCOMPARE(SequenceBuilder::similarity(a, b) >= SequenceBuilder::kMinSimilarity, continuous);
    }

    void missingSignatureCannotBeCompared()
    {
        QCOMPARE(SequenceBuilder::similarity({}, view(1, 0)), -1.0);
    }

    // A bag topic's frames are ordered by record time; a pause of more than three typical
    // intervals ends a sequence even where the picture continues.
    void aTimeGapEndsABagSequence()
    {
        QList<FrameSignature> frames;
        qint64 id = 1;
        const QString key = "bag:/bags/run|/camera/image_raw";
        const qint64 start = 1700000000000000000, interval = 33'333'333; // 30 Hz
        for (int i = 0; i < 5; ++i)
            frames.append({id++, key, start + i * interval, view(7, i)});
        for (int i = 5; i < 9; ++i) // the robot stopped recording for 2 s
            frames.append({id++, key, start + 2'000'000'000 + i * interval, view(7, i)});
        frames.append({id++, key, start + 2'000'000'000 + 9 * interval + interval / 2, view(7, 9)});
        const QList<SequenceAssignment> result = SequenceBuilder::build(frames);
        QCOMPARE(result[0].sequenceId, result[4].sequenceId);
        QVERIFY(result[0].sequenceId > 0);
        QVERIFY(result[5].sequenceId != result[4].sequenceId);
        QCOMPARE(result[5].sequenceId, result[9].sequenceId); // a slightly late frame stays in
        QCOMPARE(result[9].index, 4);
    }

    void runsOfContinuousFramesBecomeSequences()
    {
        QList<FrameSignature> frames;
        qint64 id = 1;
        // A video of 5 continuous frames, then a cut to another scene for 4 frames.
        for (int i = 0; i < 5; ++i)
            frames.append({id++, "video:v.mp4", i, view(7, i)});
        for (int i = 5; i < 9; ++i)
            frames.append({id++, "video:v.mp4", i, view(8, i)});
        // Unrelated stills named as a series.
        for (int i = 0; i < 4; ++i)
            frames.append({id++, "series:/x/IMG_|.jpg", i + 1, view(100 + i, 0)});
        // A real numbered series with a gap too large to be continuous.
        frames.append({id++, "series:/y/f_|.jpg", 1, view(9, 0)});
        frames.append({id++, "series:/y/f_|.jpg", 2, view(9, 1)});
        frames.append({id++, "series:/y/f_|.jpg", 3, view(9, 2)});
        frames.append({id++, "series:/y/f_|.jpg", 50, view(9, 3)});
        // A frame outside any group.
        frames.append({id++, "", -1, view(9, 0)});

        const QList<SequenceAssignment> result = SequenceBuilder::build(frames);
        QCOMPARE(result.size(), frames.size());
        QList<qint64> sequenceOf;
        QList<int> indexOf;
        for (const SequenceAssignment &a : result) {
            sequenceOf << a.sequenceId;
            indexOf << a.index;
        }
        QCOMPARE(sequenceOf, (QList<qint64>{1, 1, 1, 1, 1, 2, 2, 2, 2, 0, 0, 0, 0, 3, 3, 3, 0, 0}));
        QCOMPARE(indexOf.mid(0, 9), (QList<int>{0, 1, 2, 3, 4, 0, 1, 2, 3}));
    }
};

QTEST_GUILESS_MAIN(TestSequenceBuilder)
#include "tst_sequencebuilder.moc"
