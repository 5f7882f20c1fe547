#include "dialogs/exportdialog.h"
#include "export/datasetvalidator.h"
#include "exportfixture.h"

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QMessageBox>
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
    void initTestCase()
    {
        QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store));
    }

    void previewFollowsTheOptions()
    {
        ExportDialog dialog(&m_store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        auto *table = dialog.findChild<QTableWidget *>("exportPreview");
        const ExportPlan expected = DatasetExporter(&m_store, dialog.options()).plan();
        QCOMPARE(dialog.previewPlan().items.size(), expected.items.size());
        QCOMPARE(table->item(table->rowCount() - 2, 0)->text().toInt(),
                 expected.split.images[0]); // "images" row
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
        // Done says what was written where, and offers Close and the folder instead of Export.
        QVERIFY2(dialog.resultText().contains(QDir(m_dir.filePath("dataset")).absolutePath()),
                 qPrintable(dialog.resultText()));
        QVERIFY2(dialog.summaryText().contains("were written"), qPrintable(dialog.summaryText()));
        QVERIFY(!dialog.summaryText().contains("would be"));
        QVERIFY(!dialog.resultText().contains("--"));
        QVERIFY(!dialog.findChild<QPushButton *>("exportButton")->isVisible());
        QVERIFY(dialog.findChild<QPushButton *>("openFolderButton")->isVisible());
        auto *close = dialog.findChild<QPushButton *>("cancelButton");
        QCOMPARE(close->text(), QStringLiteral("Close"));
        QCOMPARE(DatasetValidator::validate(m_dir.filePath("dataset"), YoloFormat::Detect),
                 QStringList());
        int withSplit = 0;
        for (const Frame &f : m_store.frames())
            withSplit += !f.split.isEmpty();
        QCOMPARE(withSplit, int(dialog.previewPlan().items.size()));
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT_EXPORT"))
            dialog.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT_EXPORT"));
        QTest::mouseClick(close, Qt::LeftButton);
        QVERIFY(!dialog.isVisible());
        QCOMPARE(dialog.result(), int(QDialog::Accepted));
    }

    // The Foxglove format: its preview counts the bag frames it would write, the dataset's
    // options step aside, and Export writes one MCAP file per bag.
    void exportsLabelsBackIntoTheRecording()
    {
        MARKERLABEL_REQUIRE_ROSBAGS();
        ProjectStore store;
        QVERIFY(store.open(m_dir.filePath("bags.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        QVERIFY(store.setMarkerSet(MarkerSet::fromIds("DICT_6X6_250", {23, 40, 62, 98, 124, 203})));
        QVERIFY(test::addImported(store, {test::rosbagsDir() + "/r2_mono8_lz4.mcap",
                                          m_dir.filePath("demo/stills")}) > 8);
        DetectorConfig config;
        config.markers = *store.markerSet();
        AnnotateJob annotate(&store, FrameDetector::create(config, nullptr),
                             store.framesToAnnotate(false), 2);
        QVERIFY(test::runToEnd(annotate));
        ExportDialog dialog(&store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        auto *format = dialog.findChild<QComboBox *>("exportFormat");
        format->setCurrentIndex(format->findData(-1));
        QVERIFY(updated.wait(10000));
        QVERIFY2(dialog.summaryText().contains("8 labelled frames</b> of 1 ROS bags"),
                 qPrintable(dialog.summaryText()));
        QVERIFY(!dialog.findChild<QComboBox *>("exportInclude")->isVisible());
        QVERIFY(!dialog.findChild<QTableWidget *>("exportPreview")->isVisible());
        dialog.setOutputDir(m_dir.filePath("foxglove"));
        QSignalSpy finished(&dialog, &ExportDialog::exportFinished);
        QTest::mouseClick(dialog.findChild<QPushButton *>("exportButton"), Qt::LeftButton);
        QVERIFY(finished.wait(60000));
        QVERIFY2(finished[0][0].toBool(), qPrintable(dialog.resultText()));
        QVERIFY2(dialog.resultText().contains("1 file(s) for 1 bags, 8 annotation messages"),
                 qPrintable(dialog.resultText()));
        QCOMPARE(QDir(m_dir.filePath("foxglove")).entryList({"*.markerlabel.mcap"}).size(), 1);
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT_FOXGLOVE"))
            dialog.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT_FOXGLOVE"));
    }

    // An empty split is said in the preview and asked about before a file is written.
    void anEmptySplitIsWarnedBeforeWriting()
    {
        ExportDialog dialog(&m_store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        const QString out = m_dir.filePath("no-test");
        dialog.setOutputDir(out);
        auto *split = dialog.findChild<QLineEdit *>("exportSplitValues");
        split->selectAll();
        QTest::keyClicks(split, "0.8,0.2,0");
        dialog.findChild<QCheckBox *>("exportResplit")
            ->setChecked(true); // the earlier test's splits stay otherwise
        QVERIFY(updated.wait(10000));
        QCOMPARE(dialog.previewPlan().split.images[int(Split::Test)], 0);
        QVERIFY2(dialog.summaryText().contains("No image goes to test"),
                 qPrintable(dialog.summaryText()));
        auto *exportButton = dialog.findChild<QPushButton *>("exportButton");
        QVERIFY(exportButton->isEnabled());
        QTest::mouseClick(exportButton, Qt::LeftButton);
        QMessageBox *ask = nullptr;
        QTRY_VERIFY((ask = dialog.findChild<QMessageBox *>("emptySplitWarning")) &&
                    ask->isVisible());
        QTest::keyClick(ask, Qt::Key_Escape); // the default: do not write
        QTRY_VERIFY(!dialog.findChild<QMessageBox *>("emptySplitWarning"));
        QVERIFY(!QFileInfo::exists(out));
        QTest::mouseClick(exportButton, Qt::LeftButton);
        QTRY_VERIFY((ask = dialog.findChild<QMessageBox *>("emptySplitWarning")) &&
                    ask->isVisible());
        QSignalSpy finished(&dialog, &ExportDialog::exportFinished);
        QTest::mouseClick(ask->findChild<QPushButton *>("exportAnywayButton"), Qt::LeftButton);
        QVERIFY(finished.wait(60000));
        QVERIFY2(finished[0][0].toBool(), qPrintable(dialog.resultText()));
        QVERIFY(dialog.resultText().contains("test 0"));
        QVERIFY(QFileInfo::exists(out + "/data.yaml"));
    }

    // The dialog's messages name its own controls, never the CLI's flags.
    void messagesUseTheDialogsWords()
    {
        const QString foreign = m_dir.filePath("foreign");
        QVERIFY(QDir().mkpath(foreign));
        QFile note(foreign + "/notes.txt");
        QVERIFY(note.open(QIODevice::WriteOnly));
        note.write("mine");
        note.close();
        ExportDialog dialog(&m_store);
        dialog.show();
        QSignalSpy updated(&dialog, &ExportDialog::previewUpdated);
        QVERIFY(updated.wait(10000));
        dialog.findChild<QCheckBox *>("exportResplit")
            ->setChecked(true); // no empty split from the last test
        QVERIFY(updated.wait(10000));
        QVERIFY2(!dialog.summaryText().contains("--"), qPrintable(dialog.summaryText()));
        dialog.setOutputDir(foreign);
        QSignalSpy finished(&dialog, &ExportDialog::exportFinished);
        QTest::mouseClick(dialog.findChild<QPushButton *>("exportButton"), Qt::LeftButton);
        QVERIFY(finished.wait(60000));
        QVERIFY(!finished[0][0].toBool());
        QVERIFY2(dialog.resultText().contains("Write into a non-empty folder"),
                 qPrintable(dialog.resultText()));
        QVERIFY2(!dialog.resultText().contains("--"), qPrintable(dialog.resultText()));
        QVERIFY(dialog.findChild<QPushButton *>("exportButton")
                    ->isVisible()); // nothing written: try again
        QCOMPARE(QDir(foreign).entryList(QDir::NoDotAndDotDot | QDir::AllEntries),
                 QStringList{"notes.txt"});
    }
};

QTEST_MAIN(TestExportDialog)
#include "tst_exportdialog.moc"
