#include "review/framelistmodel.h"

#include <QAbstractItemModelTester>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestFrameListModel : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;
    static constexpr int kFrames = 1000;

private slots:
    void initTestCase()
    {
        QVERIFY(m_store.open(m_dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                             nullptr));
        QList<NewFrame> frames;
        for (int i = 0; i < kFrames; ++i)
            frames.append(
                {m_dir.filePath(QStringLiteral("f%1.jpg").arg(kFrames - i, 4, 10, QChar('0'))),
                 QStringLiteral("f%1.jpg").arg(kFrames - i, 4, 10, QChar('0')), "", -1});
        QCOMPARE(m_store.addFrames(frames), kFrames);
        QList<FrameDetection> detections;
        const QList<Frame> all = m_store.frames();
        for (int i = 0; i < kFrames; ++i) {
            FrameDetection d;
            d.frameId = all[i].id;
            d.ok = true;
            d.width = 640;
            d.height = 480;
            d.sharpness = (i * 37) % 1000; // a shuffled order
            if (i % 4 == 0)
                d.flags = {"needs_review", "no_marker_found"};
            if (i % 2 == 1) {
                Label l;
                l.markerId = 101;
                l.classIndex = 0;
                l.corners = {QPointF(0, 0), QPointF(10, 0), QPointF(10, 10), QPointF(0, 10)};
                d.labels = {l};
            }
            detections << d;
        }
        QVERIFY(m_store.saveDetections(detections));
        QVERIFY(m_store.setReviewState(all[0].id, ReviewState::Reviewed)); // flagged, reviewed
        QVERIFY(m_store.setReviewState(all[8].id, ReviewState::Excluded)); // flagged, excluded
        QVERIFY(m_store.setReviewState(all[3].id, ReviewState::Negative));
        Label manual;
        manual.frameId = all[5].id;
        manual.markerId = 102;
        manual.classIndex = 1;
        manual.source = LabelSource::Manual;
        manual.status = LabelStatus::Accepted;
        manual.corners = {QPointF(20, 20), QPointF(30, 20), QPointF(30, 30), QPointF(20, 30)};
        QVERIFY(m_store.insertLabel(manual));
        Label suggestion = manual;
        suggestion.frameId = all[7].id;
        suggestion.source = LabelSource::Propagated;
        suggestion.status = LabelStatus::Suggested;
        QVERIFY(m_store.insertLabel(suggestion));
    }

    void filtersAndCounts_data()
    {
        QTest::addColumn<int>("filter");
        QTest::addColumn<int>("expected");
        QTest::newRow("all") << int(FrameFilter::All) << kFrames;
        QTest::newRow("needs review") << int(FrameFilter::NeedsReview) << kFrames / 4 - 2;
        QTest::newRow("unreviewed") << int(FrameFilter::Unreviewed) << kFrames - 3;
        QTest::newRow("has suggestions") << int(FrameFilter::HasSuggestions) << 1;
        QTest::newRow("accepted") << int(FrameFilter::Accepted) << 1;
        QTest::newRow("manual") << int(FrameFilter::Manual) << 1;
        QTest::newRow("negatives") << int(FrameFilter::Negatives) << 1;
        QTest::newRow("excluded") << int(FrameFilter::Excluded) << 1;
        QTest::newRow("hard examples") << int(FrameFilter::HardExamples) << kFrames / 4 - 1;
    }
    void filtersAndCounts()
    {
        QFETCH(int, filter);
        QFETCH(int, expected);
        FrameListModel model;
        QAbstractItemModelTester tester(&model,
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        model.setStore(&m_store);
        model.setFilter(FrameFilter(filter));
        QCOMPARE(model.rowCount(), expected);
        QCOMPARE(model.filterCounts().at(filter), expected);
    }

    void sortOrders()
    {
        FrameListModel model;
        model.setStore(&m_store);
        model.setFrameSort(FrameSort::Name);
        QCOMPARE(model.frameAt(0).displayName, QStringLiteral("f0001.jpg"));
        QCOMPARE(model.frameAt(kFrames - 1).displayName, QStringLiteral("f1000.jpg"));
        model.setFrameSort(FrameSort::Sharpness);
        double last = -1;
        for (int row = 0; row < model.rowCount(); row += 7) { // crosses many fetch pages
            const double s = model.frameAt(row).sharpness;
            QVERIFY(s >= last);
            last = s;
        }
        model.setFrameSort(FrameSort::ImportOrder);
        QCOMPARE(model.frameAt(0).displayName, QStringLiteral("f1000.jpg"));
    }

    void rowsCarryRoles()
    {
        FrameListModel model;
        model.setStore(&m_store);
        const QModelIndex first = model.index(0);
        QCOMPARE(model.data(first, FrameListModel::FrameIdRole).toLongLong(), model.idAt(0));
        QCOMPARE(model.rowOf(model.idAt(0)), 0);
        // Frame 0 is flagged but reviewed: out of the review queue, its flags kept as history.
        QVERIFY(!model.data(first, FrameListModel::NeedsReviewRole).toBool());
        QVERIFY(model.data(model.index(4), FrameListModel::NeedsReviewRole)
                    .toBool()); // flagged, unreviewed
        QCOMPARE(model.data(model.index(1), FrameListModel::LabelCountRole).toInt(), 1);
        QVERIFY(model.data(first, Qt::DisplayRole).toString().contains("f1000.jpg"));
        // The tooltip says the flags in words, why each is set, and where the file is.
        const QString tip = model.data(first, Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains("no marker found: Nothing was read") &&
                     !tip.contains("no_marker_found"),
                 qPrintable(tip));
        QVERIFY2(tip.contains(m_store.absolutePath(model.frameAt(0).path)), qPrintable(tip));
    }

    void editedRowUpdatesButStaysUntilRefresh()
    {
        FrameListModel model;
        model.setStore(&m_store);
        model.setFilter(FrameFilter::NeedsReview);
        const int before = model.rowCount();
        const qint64 id = model.idAt(0);
        QSignalSpy changed(&model, &QAbstractItemModel::dataChanged);
        QVERIFY(m_store.setReviewState(id, ReviewState::Reviewed));
        model.refreshFrame(id);
        QCOMPARE(changed.size(), 1);
        QCOMPARE(model.rowCount(), before); // no jump under the reviewer
        QCOMPARE(model.frameAt(0).reviewState, ReviewState::Reviewed);
        model.refresh();
        QCOMPARE(model.rowCount(), before - 1);
        QVERIFY(m_store.setReviewState(id, ReviewState::Unreviewed));
    }

    void closedStoreIsEmpty()
    {
        FrameListModel model;
        model.setStore(nullptr);
        QCOMPARE(model.rowCount(), 0);
        QCOMPARE(model.frameAt(3).id, 0);
        QCOMPARE(model.filterCounts().size(), 2 * kFrameFilterCount);
    }
};

QTEST_GUILESS_MAIN(TestFrameListModel)
#include "tst_framelistmodel.moc"
