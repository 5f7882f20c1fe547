#include "evaluation/sweep.h"
#include "evaluation/sweepplot.h"
#include "export/datasetexporter.h"
#include "exportfixture.h"
#include "jobs/sweepjob.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
QRectF at(double x)
{
    return QRectF(x, 0, 10, 10);
}

// Four frames, one marker each. The model is right with falling confidence, and once wrong:
//   f1: 101 found at 0.9    f2: 101 found at 0.65   f3: 102 read as 103 at 0.45   f4: nothing
// plus a false detection at 0.35 on f4. OpenCV finds f1 only.
QList<SweepFrame> frames()
{
    return {{1, "f1.jpg", 200, {{101, at(0)}}},
            {2, "f2.jpg", 20, {{101, at(0)}}},
            {3, "f3.jpg", 20, {{102, at(0)}}},
            {4, "f4.jpg", 80, {{104, at(0)}}}};
}
QHash<qint64, QList<Detection>> model()
{
    return {{1, {{101, at(0), 0.9}}},
            {2, {{101, at(1), 0.65}}},
            {3, {{103, at(0), 0.45}}},
            {4, {{104, at(50), 0.35}}}};
}
QHash<QString, QHash<qint64, QList<Detection>>> openCv()
{
    return {{"opencv_default", {{1, {{101, at(0), 1.0}}}}}};
}
} // namespace

class TestSweep : public QObject
{
    Q_OBJECT
private slots:
    void ratesPerThreshold_data()
    {
        QTest::addColumn<int>("row");
        QTest::addColumn<int>("correct");
        QTest::addColumn<int>("wrongId");
        QTest::addColumn<int>("falseDetections");
        QTest::addColumn<int>("detections");
        QTest::newRow("0.3") << 0 << 2 << 1 << 1 << 4;
        QTest::newRow("0.4") << 1 << 2 << 1 << 0 << 3;
        QTest::newRow("0.5") << 2 << 2 << 0 << 0 << 2;
        QTest::newRow("0.6") << 3 << 2 << 0 << 0 << 2;
        QTest::newRow("0.7") << 4 << 1 << 0 << 0 << 1;
        QTest::newRow("0.8") << 5 << 1 << 0 << 0 << 1;
    }
    void ratesPerThreshold()
    {
        QFETCH(int, row);
        QFETCH(int, correct);
        QFETCH(int, wrongId);
        QFETCH(int, falseDetections);
        QFETCH(int, detections);
        const SweepResult r = Sweep::run(frames(), model(), openCv(), {});
        QCOMPARE(r.rows.size(), 7);
        const SweepRow &s = r.rows[row];
        QCOMPARE(s.method, QStringLiteral("model"));
        QCOMPARE(s.counts.correct, correct);
        QCOMPARE(s.counts.wrongId, wrongId);
        QCOMPARE(s.counts.falseDetections, falseDetections);
        QCOMPARE(s.counts.detections, detections);
        QCOMPARE(s.counts.groundTruth, 4);
        QCOMPARE(s.counts.missed, 4 - correct - wrongId);
    }

    void baselineAndRecommendation()
    {
        const SweepResult r = Sweep::run(frames(), model(), openCv(), {});
        const SweepRow &base = r.rows.last();
        QCOMPARE(base.method, QStringLiteral("opencv_default"));
        QVERIFY(!base.threshold);
        QCOMPARE(base.counts.recognitionRate(), 0.25);
        // recognition - misidentification: 0.3: 0.5-0.5, 0.4: 0.5-0.33, 0.5: 0.5-0 (best, first),
        // 0.6: same.
        QCOMPARE(*r.recommended, 0.5);
        SweepOptions ceiling;
        ceiling.maxMisidentification = 0.4;
        QCOMPARE(*Sweep::run(frames(), model(), openCv(), ceiling).recommended,
                 0.4); // 0.5 recognition at 0.33
        ceiling.maxMisidentification = -1;
        QVERIFY(!Sweep::run(frames(), model(), openCv(), ceiling).recommended);
        QCOMPARE(r.modelRightOpencvMissed, QStringList{"f2.jpg"});
        QVERIFY(r.opencvRightModelMissed.isEmpty());
        QStringList buckets;
        for (const auto &c : r.conditions)
            buckets << c.bucket;
        QVERIFY(buckets.contains("low sharpness") && buckets.contains("high sharpness"));
    }

    void csvHasTheContractHeader()
    {
        const QString csv = Sweep::toCsv(Sweep::run(frames(), model(), openCv(), {}));
        const QStringList lines = csv.trimmed().split('\n');
        QCOMPARE(lines[0],
                 QStringLiteral(
                     "method,threshold,recognition_rate,misidentification_rate,correct,wrong_id,"
                     "false_detections,missed,ground_truth,detections"));
        QCOMPARE(lines[1], QStringLiteral("model,0.30,0.500000,0.500000,2,1,1,1,4,4"));
        QCOMPARE(lines.last(), QStringLiteral("opencv_default,,0.250000,0.000000,1,0,0,3,4,1"));
    }

    void thresholds_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<int>("count");
        QTest::newRow("default") << "0.3:0.8:0.1" << 6;
        QTest::newRow("fine") << "0.25:0.95:0.05" << 15;
        QTest::newRow("one") << "0.5:0.5:0.1" << 1;
        QTest::newRow("backwards") << "0.8:0.3:0.1" << -1;
        QTest::newRow("zero step") << "0.3:0.8:0" << -1;
        QTest::newRow("words") << "low:high:step" << -1;
    }
    void thresholds()
    {
        QFETCH(QString, text);
        QFETCH(int, count);
        QString error;
        const auto values = Sweep::parseThresholds(text, &error);
        QCOMPARE(values ? int(values->size()) : -1, count);
        if (!values)
            QVERIFY(error.contains(text));
        else
            QVERIFY(std::abs(values->last() - text.split(':')[1].toDouble()) < 1e-9);
    }

    void writesFilesAndReadablePlots()
    {
        QTemporaryDir dir;
        const SweepResult r = Sweep::run(frames(), model(), openCv(), {});
        QString error;
        QVERIFY(Sweep::write(r, dir.path(), &error));
        QVERIFY(SweepPlot::writeAll(r, dir.path(), &error));
        for (const char *f : {"sweep.csv", "sweep.json", "recognition.png", "recognition.svg",
                              "misidentification.png", "misidentification.svg"})
            QVERIFY2(QFile::exists(dir.filePath(f)), f);
        const QImage png(dir.filePath("recognition.png"));
        QCOMPARE(png.size(), QSize(900, 600));
        int blue = 0, red = 0, dark = 0;
        for (int y = 0; y < png.height(); y += 2)
            for (int x = 0; x < png.width(); x += 2) {
                const QColor c = png.pixelColor(x, y);
                blue += c.blue() > 150 && c.red() < 80;
                red += c.red() > 180 && c.green() < 80;
                dark += c.lightness() < 60; // axes and text
            }
        QVERIFY2(blue > 100 && red > 50 && dark > 500,
                 qPrintable(QStringLiteral("%1 %2 %3").arg(blue).arg(red).arg(dark)));
        QFile svg(dir.filePath("misidentification.svg"));
        QVERIFY(svg.open(QIODevice::ReadOnly));
        const QByteArray text = svg.readAll();
        QVERIFY(text.contains("<svg"));
        QVERIFY(text.contains("Misidentification rate"));
        if (qEnvironmentVariableIsSet("MARKERLABEL_PLOT_DIR")) {
            SweepPlot::writeAll(r, qEnvironmentVariable("MARKERLABEL_PLOT_DIR"), &error);
        }
    }

private:
    static bool runSweep(ProjectStore &store, const SweepRequest &request, SweepResult *result,
                         QStringList *problems, QString *error)
    {
        SweepJob job(&store, request);
        if (!test::runToEnd(job)) {
            *error = QStringLiteral("the sweep did not finish");
            return false;
        }
        *result = job.result();
        *problems = job.problems();
        *error = job.errorString();
        return !job.hasFailed();
    }

private slots:
    // The whole path on a project: reviewed ground truth, a predictions folder made from it, the
    // tiny ONNX model, and the cache.
    void runnerOnAProject()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        ExportOptions exportOptions;
        exportOptions.outDir = dir.filePath("ds");
        exportOptions.split.ratios = {0.4, 0.3, 0.3};
        QString error;
        QVERIFY2(DatasetExporter::exportProject(&store, exportOptions, nullptr, nullptr, &error),
                 qPrintable(error));
        // Perfect predictions for every test frame, written as `yolo predict` would.
        const int truthMarkers = test::writePerfectPredictions(store, dir.filePath("preds"));
        QVERIFY(truthMarkers > 0);
        SweepRequest request;
        request.predictionsDir = dir.filePath("preds");
        SweepResult result;
        QStringList problems;
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        QVERIFY(problems.isEmpty());
        const SweepRow &at05 = result.rows[2];
        QCOMPARE(at05.counts.groundTruth, truthMarkers);
        QCOMPARE(at05.counts.recognitionRate(), 1.0);
        QCOMPARE(at05.counts.misidentificationRate(), 0.0);
        QCOMPARE(result.rows[5].counts.detections, truthMarkers); // 0.87 passes even 0.8

        request.predictionsDir.clear();
        request.model = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        QCOMPARE(result.rows.size(), 8); // 6 thresholds, plain and robust OpenCV
        QCOMPARE(result.rows[7].method, QStringLiteral("opencv_robust"));
        // Inference ran once per frame and is cached under the model's content: a second sweep
        // reads the cache.
        const qint64 cached = store.predictionSet("model", [&] {
            QFile model(request.model);
            model.open(QIODevice::ReadOnly);
            return QStringLiteral("sha256=%1|floor=0.3")
                .arg(QString::fromLatin1(
                    QCryptographicHash::hash(model.readAll(), QCryptographicHash::Sha256).toHex()));
        }());
        QCOMPARE(int(store.framesWithPredictions(cached).size()), result.frames);
        request.frames = SweepFrames::Reviewed;
        QVERIFY(runSweep(store, request, &result, &problems, &error));
        QVERIFY(result.frames > 0);

        // Another model copied over this one as `cp -p` does (same name, size and time) is
        // another model: the cache keyed by content does not answer for it. This one has a
        // class too many, so running it is what says so.
        const QString model = dir.filePath("model.onnx");
        QVERIFY(QFile::copy(request.model, model));
        request.model = model;
        request.frames = SweepFrames::Test;
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        const QString other = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo_wrong_nc.onnx");
        QCOMPARE(QFileInfo(other).size(), QFileInfo(model).size());
        const QDateTime time = QFileInfo(model).lastModified();
        QVERIFY(QFile::remove(model) && QFile::copy(other, model));
        {
            QFile touched(model);
            QVERIFY(touched.open(QIODevice::ReadWrite) &&
                    touched.setFileTime(time, QFileDevice::FileModificationTime));
        }
        QVERIFY(!runSweep(store, request, &result, &problems, &error));
        QVERIFY2(error.contains("classes"), qPrintable(error));

        // An image overwritten since it was annotated: its ground truth and cached detections
        // are of the old image, so it is left out, by name.
        request.model = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        const int before = result.frames;
        QStringList testImages;
        QString changed;
        for (const Frame &f : store.frames())
            if (f.split == QLatin1String("test")) {
                testImages << store.absolutePath(f.path);
                if (changed.isEmpty())
                    changed = f.displayName;
            }
        QVERIFY(testImages.size() >= 2);
        QVERIFY(QFile::remove(testImages[0]) && QFile::copy(testImages[1], testImages[0]));
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        QCOMPARE(result.frames, before - 1);
        QVERIFY2(
            problems.join('\n').contains(changed + ": the image changed since it was annotated"),
            qPrintable(problems.join('\n')));
    }

    // --export DIR judges the export's test split by the labels it holds, also automatic labels
    // nobody reviewed (--include all): the robust detector wrote them, so it recognises them
    // all, and nothing of the export counts as a false detection. A label line the data.yaml
    // cannot name leaves its frame out, by file and line.
    void anExportsTestSplitIsJudgedByItsLabelFiles()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        ExportOptions exportOptions;
        exportOptions.outDir = dir.filePath("ds");
        exportOptions.split.ratios = {0.4, 0.3, 0.3};
        exportOptions.include = IncludeMode::All;
        QString error;
        QVERIFY2(DatasetExporter::exportProject(&store, exportOptions, nullptr, nullptr, &error),
                 qPrintable(error));
        int exportedLines = 0, labelFiles = 0;
        QString someLabelFile;
        for (const QString &file : test::filesUnder(dir.filePath("ds/labels/test"))) {
            QFile f(dir.filePath("ds/labels/test/" + file));
            QVERIFY(f.open(QIODevice::ReadOnly));
            const int lines = int(f.readAll().trimmed().split('\n').size());
            ++labelFiles;
            if (f.size() > 0) {
                exportedLines += lines;
                someLabelFile = f.fileName();
            }
        }
        QVERIFY(labelFiles > 1 && exportedLines > 0);
        test::writePerfectPredictions(store, dir.filePath("preds"));
        SweepRequest request;
        request.predictionsDir = dir.filePath("preds");
        request.frames = SweepFrames::Export;
        request.exportDir = dir.filePath("ds");
        SweepResult result;
        QStringList problems;
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        QCOMPARE(result.frames, labelFiles);
        QCOMPARE(result.truthLabels, exportedLines);
        const SweepRow &robust = result.rows.last();
        QCOMPARE(robust.method, QStringLiteral("opencv_robust"));
        QCOMPARE(robust.counts.groundTruth, exportedLines);
        QCOMPARE(robust.counts.recognitionRate(), 1.0);
        QCOMPARE(robust.counts.misidentificationRate(), 0.0);

        QVERIFY(QFile::remove(someLabelFile));
        test::writeBytes(someLabelFile, "3 0.5 0.5 0.1 0.1\n99 0.5 0.5 0.1 0.1\n");
        QVERIFY2(runSweep(store, request, &result, &problems, &error), qPrintable(error));
        QCOMPARE(result.frames, labelFiles - 1);
        QVERIFY2(problems.join('\n').contains(someLabelFile + ":2: class 99"),
                 qPrintable(problems.join('\n')));
    }
};

QTEST_MAIN(TestSweep)
#include "tst_sweep.moc"
