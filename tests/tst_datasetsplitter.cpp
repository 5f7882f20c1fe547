#include "export/datasetsplitter.h"

#include <QTest>

using namespace markerlabel;

namespace {
// 300 single frames over 6 classes, 10 sequences of 8 frames, 20 backgrounds.
QList<SplitItem> corpus()
{
    QList<SplitItem> items;
    qint64 id = 1;
    for (int i = 0; i < 300; ++i)
        items.append({id++, 0, {i % 6}, std::nullopt});
    for (int s = 1; s <= 10; ++s)
        for (int k = 0; k < 8; ++k)
            items.append({id++, s, {s % 6, (s + 1) % 6}, std::nullopt});
    for (int i = 0; i < 20; ++i)
        items.append({id++, 0, {}, std::nullopt});
    return items;
}
} // namespace

class TestDatasetSplitter : public QObject
{
    Q_OBJECT
private slots:
    void sameSeedSameSplit()
    {
        SplitOptions options;
        options.seed = 5;
        const SplitResult a = DatasetSplitter::split(corpus(), options);
        const SplitResult b = DatasetSplitter::split(corpus(), options);
        QCOMPARE(a.assignment, b.assignment);
        options.seed = 6;
        QVERIFY(DatasetSplitter::split(corpus(), options).assignment != a.assignment);
    }

    void sequencesNeverStraddle()
    {
        const QList<SplitItem> items = corpus();
        const SplitResult r = DatasetSplitter::split(items, {});
        QHash<qint64, Split> sequenceSplit;
        for (const SplitItem &item : items) {
            if (!item.sequenceId)
                continue;
            const Split s = r.assignment.value(item.frameId);
            if (sequenceSplit.contains(item.sequenceId))
                QCOMPARE(sequenceSplit.value(item.sequenceId), s);
            sequenceSplit.insert(item.sequenceId, s);
        }
        QCOMPARE(sequenceSplit.size(), 10);
    }

    void ratiosHoldPerClass_data()
    {
        QTest::addColumn<double>("train");
        QTest::addColumn<double>("val");
        QTest::addColumn<double>("test");
        QTest::newRow("70/15/15") << 0.7 << 0.15 << 0.15;
        QTest::newRow("80/20/0") << 0.8 << 0.2 << 0.0;
        QTest::newRow("50/25/25") << 0.5 << 0.25 << 0.25;
    }
    void ratiosHoldPerClass()
    {
        QFETCH(double, train);
        QFETCH(double, val);
        QFETCH(double, test);
        SplitOptions options;
        options.ratios = {train, val, test};
        const SplitResult r = DatasetSplitter::split(corpus(), options);
        QCOMPARE(r.assignment.size(), 400);
        QVERIFY(r.leftOut.isEmpty());
        for (int cls = 0; cls < 6; ++cls) {
            int total = 0;
            for (int s = 0; s < kSplitCount; ++s)
                total += r.labelsPerClass[s].value(cls);
            for (int s = 0; s < kSplitCount; ++s) {
                const double share = double(r.labelsPerClass[s].value(cls)) / total;
                QVERIFY2(
                    std::abs(share - options.ratios[s]) < 0.12,
                    qPrintable(QStringLiteral("class %1 split %2: %3").arg(cls).arg(s).arg(share)));
            }
        }
        if (test == 0)
            QCOMPARE(r.images[int(Split::Test)], 0);
        QVERIFY(r.backgrounds[int(Split::Train)] > 0);
    }

    void valIsNeverEmpty()
    {
        // Two labelled frames and a greedy split that would put both in train.
        const QList<SplitItem> items{{1, 0, {0}, std::nullopt}, {2, 0, {0}, std::nullopt}};
        SplitOptions options;
        options.ratios = {0.9, 0.1, 0.0};
        const SplitResult r = DatasetSplitter::split(items, options);
        QCOMPARE(r.images[int(Split::Val)], 1);
        QCOMPARE(r.images[int(Split::Train)], 1);
    }

    void perClassCountsCap()
    {
        SplitOptions options;
        options.perClass = std::array<int, kSplitCount>{20, 5, 10};
        const SplitResult r = DatasetSplitter::split(corpus(), options);
        QVERIFY(!r.leftOut.isEmpty()); // every class has more than 35 labels
        for (int cls = 0; cls < 6; ++cls) {
            QVERIFY(r.labelsPerClass[0].value(cls) <=
                    20 + 8); // a sequence may overshoot by its size
            QVERIFY(r.labelsPerClass[1].value(cls) >= 5);
            QVERIFY(r.labelsPerClass[2].value(cls) >= 10);
        }
        QCOMPARE(SplitOptions::paperCounts(), (std::array<int, kSplitCount>{130, 25, 200}));
    }

    void fixedSplitsAreKept()
    {
        QList<SplitItem> items = corpus();
        items[0].fixed = Split::Test;
        items[300].fixed = Split::Val; // the first frame of sequence 1: the whole sequence follows
        const SplitResult r = DatasetSplitter::split(items, {});
        QCOMPARE(r.assignment.value(items[0].frameId), Split::Test);
        for (int k = 0; k < 8; ++k)
            QCOMPARE(r.assignment.value(items[300 + k].frameId), Split::Val);
    }
};

QTEST_GUILESS_MAIN(TestDatasetSplitter)
#include "tst_datasetsplitter.moc"
