#include "labelpanel.h"

#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>

using namespace markerlabel;

namespace {
Label label(qint64 id, int markerId, LabelStatus status, LabelSource source,
            const QString &pass = {})
{
    Label l;
    l.id = id;
    l.markerId = markerId;
    l.status = status;
    l.source = source;
    l.pass = pass;
    l.corners = {QPointF(10, 10), QPointF(70, 10), QPointF(70, 50), QPointF(10, 50)};
    return l;
}
} // namespace

class TestLabelPanel : public QObject
{
    Q_OBJECT
private slots:
    void listsTheFramesLabels()
    {
        LabelPanel panel;
        panel.show();
        panel.setLabels({label(5, 101, LabelStatus::Auto, LabelSource::Aruco, "default+soft_half"),
                         label(6, 999, LabelStatus::Accepted, LabelSource::Manual,
                               "corrected from 213 (aruco default)")},
                        *MarkerSet::preset("rcll"), 1);
        QTableWidget *table = panel.table();
        QCOMPARE(table->rowCount(), 2);
        QCOMPARE(table->item(0, 0)->text(), QStringLiteral("101"));
        QCOMPARE(table->item(0, 1)->text(), QStringLiteral("C-CS1-O"));
        QCOMPARE(table->item(0, 2)->text(), QStringLiteral("automatic"));
        QCOMPARE(table->item(0, 4)->text(), QStringLiteral("default, soft_half"));
        QCOMPARE(table->item(0, 5)->text(), QStringLiteral("40")); // the shortest side
        QCOMPARE(table->item(1, 1)->text(), QStringLiteral("(not in the set)"));
        QCOMPARE(table->item(1, 2)->text(), QStringLiteral("manual"));
        QVERIFY(table->item(1, 4)->text().startsWith("corrected from 213"));
        QVERIFY(table->toolTip().contains("1 marker"));
    }

    void selectionGoesBothWays()
    {
        LabelPanel panel;
        panel.show();
        panel.setLabels({label(5, 101, LabelStatus::Auto, LabelSource::Aruco),
                         label(6, 102, LabelStatus::Auto, LabelSource::Aruco)},
                        *MarkerSet::preset("rcll"), 0);
        QSignalSpy selected(&panel, &LabelPanel::labelSelected);
        QSignalSpy activated(&panel, &LabelPanel::labelActivated);
        QTableWidget *table = panel.table();
        const QRect second = table->visualItemRect(table->item(1, 0));
        QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, second.center());
        QCOMPARE(selected.size(), 1);
        QCOMPARE(selected[0][0].toLongLong(), 6);
        QCOMPARE(panel.selectedLabelId(), 6);
        QTest::mouseDClick(table->viewport(), Qt::LeftButton, {}, second.center());
        QCOMPARE(activated.last()[0].toLongLong(), 6);
        // From the canvas: the row follows, and no signal echoes back.
        selected.clear();
        panel.selectLabel(5);
        QCOMPARE(panel.selectedLabelId(), 5);
        QCOMPARE(selected.size(), 0);
        panel.selectLabel(0);
        QCOMPARE(panel.selectedLabelId(), 0);
        // New labels for the same frame keep the selection.
        panel.selectLabel(6);
        panel.setLabels({label(5, 101, LabelStatus::Accepted, LabelSource::Aruco),
                         label(6, 102, LabelStatus::Auto, LabelSource::Aruco)},
                        *MarkerSet::preset("rcll"), 0);
        QCOMPARE(panel.selectedLabelId(), 6);
        QCOMPARE(selected.size(), 0);
    }
};

QTEST_MAIN(TestLabelPanel)
#include "tst_labelpanel.moc"
