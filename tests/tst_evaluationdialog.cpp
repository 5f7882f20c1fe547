#include "charts/sweepchart.h"
#include "dialogs/evaluationdialog.h"
#include "export/datasetexporter.h"
#include "exportfixture.h"

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

using namespace markerlabel;

class TestEvaluationDialog : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;

    QPushButton *runButton(EvaluationDialog &dialog)
    {
        for (QPushButton *b : dialog.findChildren<QPushButton *>())
            if (b->text() == QLatin1String("Run sweep"))
                return b;
        return nullptr;
    }

private slots:
    void initTestCase()
    {
        QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store));
        ExportOptions options;
        options.outDir = m_dir.filePath("ds");
        options.split.ratios = {0.4, 0.3, 0.3};
        QVERIFY(DatasetExporter::exportProject(&m_store, options, nullptr, nullptr, nullptr));
        QVERIFY(test::writePerfectPredictions(m_store, m_dir.filePath("preds")) > 0);
    }

    void runsASweepFromPredictionsAndAModel()
    {
        EvaluationDialog dialog(&m_store);
        dialog.show();
        dialog.setSource(m_dir.filePath("preds"));
        QTest::mouseClick(runButton(dialog), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!dialog.isRunning(), 120000);
        const SweepResult &result = dialog.chart()->result();
        QCOMPARE(result.rows.size(), 8);
        QCOMPARE(result.rows[0].counts.recognitionRate(), 1.0);
        QVERIFY2(dialog.statusText().startsWith("Done"), qPrintable(dialog.statusText()));
        // The tiny model: inference on a worker thread, then the same chart.
        dialog.setSource(QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx"));
        QTest::mouseClick(runButton(dialog), Qt::LeftButton);
        QTRY_VERIFY_WITH_TIMEOUT(!dialog.isRunning(), 120000);
        QCOMPARE(dialog.chart()->result().rows.size(), 8);
        QCOMPARE(dialog.chart()->result().rows[0].method, QStringLiteral("model"));
    }

    // A project never exported has no test split: the dialog says which choice helps, not a flag.
    void noTestSplitNamesTheGroundTruthChoice()
    {
        ProjectStore fresh;
        QVERIFY(test::makeReviewedProject(m_dir.filePath("fresh"), m_dir.filePath("fresh.mlproj"),
                                          fresh));
        EvaluationDialog dialog(&fresh);
        dialog.show();
        dialog.setSource(m_dir.filePath("preds"));
        QVERIFY(!dialog.runSweep());
        QVERIFY2(dialog.statusText().contains("All reviewed frames"),
                 qPrintable(dialog.statusText()));
        QVERIFY2(!dialog.statusText().contains("--"), qPrintable(dialog.statusText()));
    }

    // The CLI's --export DIR ground truth, chosen in the dialog with its folder.
    void groundTruthFromAnExport()
    {
        EvaluationDialog dialog(&m_store);
        dialog.show();
        dialog.setSource(m_dir.filePath("preds"));
        auto *truth = dialog.findChild<QComboBox *>("groundTruth");
        auto *folder = dialog.findChild<QLineEdit *>("groundTruthExport");
        QVERIFY(!folder->isVisible());
        truth->setCurrentIndex(truth->findData(int(SweepFrames::Export)));
        QVERIFY(folder->isVisible());
        QVERIFY(!dialog.runSweep()); // no folder yet
        QVERIFY2(dialog.statusText().contains("exported dataset"), qPrintable(dialog.statusText()));
        QTest::keyClicks(folder, m_dir.filePath("ds"));
        QVERIFY2(dialog.runSweep(), qPrintable(dialog.statusText()));
        QTRY_VERIFY_WITH_TIMEOUT(!dialog.isRunning(), 120000);
        int testImages = 0;
        for (const Frame &f : m_store.frames())
            testImages += f.split == QLatin1String("test") ? 1 : 0;
        QCOMPARE(dialog.chart()->result().frames, testImages);
    }

    // Ground truth that is partly the robust detector's own accepted reads is said, with the count.
    void groundTruthFromTheRobustPassesIsWarned()
    {
        EvaluationDialog dialog(&m_store);
        dialog.show();
        // Prediction files are named by stem, which the demo's sequences share; the model is not.
        dialog.setSource(QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx"));
        auto *truth = dialog.findChild<QComboBox *>("groundTruth");
        truth->setCurrentIndex(truth->findData(int(SweepFrames::Reviewed)));
        QVERIFY2(dialog.runSweep(), qPrintable(dialog.statusText()));
        QTRY_VERIFY_WITH_TIMEOUT(!dialog.isRunning(), 120000);
        int expected = 0, labels = 0;
        for (const Frame &f : m_store.frames()) {
            if (f.reviewState != ReviewState::Reviewed && f.reviewState != ReviewState::Negative)
                continue;
            for (const Label &l : m_store.labels(f.id))
                if (l.status == LabelStatus::Accepted) {
                    ++labels;
                    expected +=
                        l.source == LabelSource::Aruco && !l.pass.split('+').contains("default")
                            ? 1
                            : 0;
                }
        }
        QVERIFY2(expected > 0, "the fixture accepts frames the robust passes read");
        QCOMPARE(dialog.chart()->result().truthFromRobustPasses, expected);
        QCOMPARE(dialog.chart()->result().truthLabels, labels);
        auto *warning = dialog.findChild<QLabel *>("sweepWarning");
        QVERIFY(warning->isVisible());
        QVERIFY2(warning->text().contains(
                     QString("%1 of %2 ground-truth labels").arg(expected).arg(labels)) &&
                     warning->text().contains("upper bound"),
                 qPrintable(warning->text()));
    }

    // The sweep is a job: runSweep() returns at once, the GUI thread keeps handling events while
    // the model and the baselines run, and Cancel stops it with what was done kept in the cache.
    void staysResponsiveAndCancels()
    {
        QTemporaryDir dir;
        ProjectStore store; // nothing cached yet: every frame needs the model and both baselines
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        EvaluationDialog dialog(&store);
        dialog.show();
        dialog.setSource(QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx"));
        auto *truth = dialog.findChild<QComboBox *>("groundTruth");
        truth->setCurrentIndex(truth->findData(int(SweepFrames::Reviewed)));
        int ticks = 0; // events the GUI thread handled while the sweep ran
        QTimer ticker;
        connect(&ticker, &QTimer::timeout, this, [&] { ++ticks; });
        ticker.start(0);
        int progressSeen = 0;
        QSignalSpy finished(&dialog, &EvaluationDialog::sweepFinished);
        QPushButton *cancel = nullptr;
        for (QPushButton *b : dialog.findChildren<QPushButton *>())
            if (b->text() == QLatin1String("Cancel"))
                cancel = b;
        QVERIFY(cancel);
        QVERIFY2(dialog.runSweep(), qPrintable(dialog.statusText()));
        QVERIFY(dialog.isRunning()); // returned while the work goes on
        QVERIFY(!runButton(dialog)->isEnabled());
        auto *bar = dialog.findChild<QProgressBar *>();
        connect(bar, &QProgressBar::valueChanged, this,
                [&](int value) { progressSeen = std::max(progressSeen, value); });
        QTRY_VERIFY_WITH_TIMEOUT(progressSeen >= 1 || !dialog.isRunning(), 60000);
        QVERIFY2(
            dialog.isRunning(),
            "a sweep of every frame through three detectors finished before its first progress");
        QVERIFY(ticks > 0);
        QVERIFY(bar->isVisible());
        QTest::mouseClick(cancel, Qt::LeftButton);
        QVERIFY(dialog.isVisible()); // Cancel stops the sweep, not the dialog
        QTRY_VERIFY_WITH_TIMEOUT(finished.size() == 1, 60000);
        QCOMPARE(finished.first().first().toBool(), false);
        QVERIFY2(dialog.statusText().contains("cancelled"), qPrintable(dialog.statusText()));
        QVERIFY(runButton(dialog)->isEnabled());
        QVERIFY(!bar->isVisible());
        // Run again: it finishes, and the frames done before the cancel came from the cache.
        QVERIFY(dialog.runSweep());
        QTRY_VERIFY_WITH_TIMEOUT(finished.size() == 2, 120000);
        QCOMPARE(finished.last().first().toBool(), true);
        QCOMPARE(dialog.chart()->result().rows.size(), 8);
    }

    void badSourceIsExplained()
    {
        EvaluationDialog dialog(&m_store);
        dialog.show();
        QVERIFY(!dialog.runSweep());
        QVERIFY(dialog.statusText().contains("Choose"));
        dialog.setSource(m_dir.filePath("missing.onnx"));
        QVERIFY(!dialog.runSweep());
        QVERIFY(dialog.statusText().contains("missing.onnx"));
    }
};

QTEST_MAIN(TestEvaluationDialog)
#include "tst_evaluationdialog.moc"
