#include "charts/sweepchart.h"
#include "dialogs/evaluationdialog.h"
#include "export/datasetexporter.h"
#include "exportfixture.h"

#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTest>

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
        const SweepResult &result = dialog.chart()->result();
        QCOMPARE(result.rows.size(), 8);
        QCOMPARE(result.rows[0].counts.recognitionRate(), 1.0);
        QVERIFY2(dialog.statusText().startsWith("Done"), qPrintable(dialog.statusText()));
        // The tiny model: inference on a worker thread, then the same chart.
        dialog.setSource(QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx"));
        QTest::mouseClick(runButton(dialog), Qt::LeftButton);
        QCOMPARE(dialog.chart()->result().rows.size(), 8);
        QCOMPARE(dialog.chart()->result().rows[0].method, QStringLiteral("model"));
    }

    // A project never exported has no test split: the dialog says which choice helps, not a flag.
    void noTestSplitNamesTheGroundTruthChoice()
    {
        ProjectStore fresh;
        QVERIFY(test::makeReviewedProject(m_dir.filePath("fresh"), m_dir.filePath("fresh.mlproj"), fresh));
        EvaluationDialog dialog(&fresh);
        dialog.show();
        dialog.setSource(m_dir.filePath("preds"));
        QVERIFY(!dialog.runSweep());
        QVERIFY2(dialog.statusText().contains("All reviewed frames"), qPrintable(dialog.statusText()));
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
        int expected = 0, labels = 0;
        for (const Frame &f : m_store.frames()) {
            if (f.reviewState != ReviewState::Reviewed && f.reviewState != ReviewState::Negative)
                continue;
            for (const Label &l : m_store.labels(f.id))
                if (l.status == LabelStatus::Accepted) {
                    ++labels;
                    expected += l.source == LabelSource::Aruco && !l.pass.split('+').contains("default") ? 1 : 0;
                }
        }
        QVERIFY2(expected > 0, "the fixture accepts frames the robust passes read");
        QCOMPARE(dialog.chart()->result().truthFromRobustPasses, expected);
        QCOMPARE(dialog.chart()->result().truthLabels, labels);
        auto *warning = dialog.findChild<QLabel *>("sweepWarning");
        QVERIFY(warning->isVisible());
        QVERIFY2(warning->text().contains(QString("%1 of %2 ground-truth labels").arg(expected).arg(labels))
                     && warning->text().contains("upper bound"),
                 qPrintable(warning->text()));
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
