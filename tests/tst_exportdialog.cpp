#include "dialogs/exportdialog.h"
#include "export/datasetvalidator.h"
#include "exportfixture.h"

#include <QComboBox>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestExportDialog : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;

private slots:
    void initTestCase() { QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store)); }

    void previewFollowsTheOptions()
    {
        ExportDialog dialog(&m_store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        auto *table = dialog.findChild<QTableWidget *>("exportPreview");
        const ExportPlan expected = DatasetExporter(&m_store, dialog.options()).plan();
        QCOMPARE(dialog.previewPlan().items.size(), expected.items.size());
        QCOMPARE(table->item(table->rowCount() - 2, 0)->text().toInt(), expected.split.images[0]); // "images" row
        const int before = int(dialog.previewPlan().items.size());
        // Including unreviewed automatic labels grows the dataset.
        auto *include = dialog.findChild<QComboBox *>("exportInclude");
        include->setCurrentIndex(include->findData(int(IncludeMode::All)));
        QVERIFY(updated.wait(10000));
        QVERIFY(dialog.previewPlan().items.size() > before);
    }

    void exportsInTheBackground()
    {
        ExportDialog dialog(&m_store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        dialog.setOutputDir(m_dir.filePath("dataset"));
        QSignalSpy finished(&dialog, &ExportDialog::exportFinished);
        QTest::mouseClick(dialog.findChild<QPushButton *>("exportButton"), Qt::LeftButton);
        QVERIFY(finished.wait(60000));
        QVERIFY2(finished[0][0].toBool(), qPrintable(dialog.resultText()));
        QVERIFY(dialog.resultText().contains("fliplr=0"));
        QCOMPARE(DatasetValidator::validate(m_dir.filePath("dataset"), YoloFormat::Detect), QStringList());
        int withSplit = 0;
        for (const Frame &f : m_store.frames())
            withSplit += !f.split.isEmpty();
        QCOMPARE(withSplit, int(dialog.previewPlan().items.size()));
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT_EXPORT"))
            dialog.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT_EXPORT"));
    }
};

QTEST_MAIN(TestExportDialog)
#include "tst_exportdialog.moc"
