#include "charts/sweepchart.h"
#include "dialogs/evaluationdialog.h"
#include "export/datasetexporter.h"
#include "exportfixture.h"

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
