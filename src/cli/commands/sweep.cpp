#include "clicommon.h"
#include "progressprinter.h"

#include "evaluation/sweepplot.h"
#include "files/outputguard.h"
#include "jobs/sweepjob.h"

#include <QDir>
#include <QFileInfo>

#include <cstdio>

namespace markerlabel::cli {

int runSweep(const QStringList &args)
{
    const QString cmd = QStringLiteral("sweep");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."),
                                     QStringLiteral("FILE"));
    const QCommandLineOption model(
        QStringLiteral("model"), QStringLiteral("Ultralytics ONNX export (YOLOv8/YOLO11 detect)."),
        QStringLiteral("M.onnx"));
    const QCommandLineOption predictions(
        QStringLiteral("predictions"),
        QStringLiteral("Folder of 'yolo predict save_txt=True save_conf=True' files."),
        QStringLiteral("DIR"));
    const QCommandLineOption frames(
        QStringLiteral("frames"),
        QStringLiteral("test (default: reviewed frames of the test split) or reviewed."),
        QStringLiteral("WHICH"), QStringLiteral("test"));
    const QCommandLineOption exportDir(QStringLiteral("export"),
                                       QStringLiteral("The test split of this export."),
                                       QStringLiteral("DIR"));
    const QCommandLineOption thresholds(QStringLiteral("thresholds"),
                                        QStringLiteral("FROM:TO:STEP (default 0.3:0.8:0.1)."),
                                        QStringLiteral("RANGE"), QStringLiteral("0.3:0.8:0.1"));
    const QCommandLineOption ceiling(
        QStringLiteral("max-misidentification"),
        QStringLiteral("Recommend the threshold with the best recognition under this rate."),
        QStringLiteral("RATE"));
    const QCommandLineOption out(QStringLiteral("out"),
                                 QStringLiteral("Folder for sweep.csv, sweep.json and the plots."),
                                 QStringLiteral("DIR"));
    for (const auto &o : {project, model, predictions, frames, exportDir, thresholds, ceiling, out})
        parser.addOption(o);
    if (int code =
            parse(parser, cmd,
                  QStringLiteral(
                      "Recognition and misidentification rates against the confidence threshold, "
                      "next to the OpenCV baseline."),
                  args);
        code >= 0)
        return code;
    if (!parser.isSet(project) || !parser.isSet(out))
        return usageError(cmd, QStringLiteral("--project FILE and --out DIR are required"));
    if (parser.isSet(model) == parser.isSet(predictions))
        return usageError(cmd, QStringLiteral("give exactly one of --model and --predictions"));
    SweepRequest request;
    request.model = parser.value(model);
    request.predictionsDir = parser.value(predictions);
    if (parser.isSet(exportDir)) {
        request.frames = SweepFrames::Export;
        request.exportDir = parser.value(exportDir);
    } else if (const auto which = fromKeyword<SweepFrames>(parser.value(frames))) {
        request.frames = *which;
    } else {
        return usageError(cmd, QStringLiteral("--frames takes %1").arg(keywordList<SweepFrames>()));
    }
    QString error;
    const std::optional<QList<double>> values =
        Sweep::parseThresholds(parser.value(thresholds), &error);
    if (!values)
        return usageError(cmd, error);
    request.options.thresholds = *values;
    if (parser.isSet(ceiling)) {
        bool ok = false;
        request.options.maxMisidentification = parser.value(ceiling).toDouble(&ok);
        if (!ok || *request.options.maxMisidentification < 0 ||
            *request.options.maxMisidentification > 1)
            return usageError(cmd,
                              QStringLiteral("--max-misidentification takes a rate from 0 to 1"));
    }
    ProjectStore store;
    if (!store.open(parser.value(project), ProjectStore::OpenMode::OpenExisting, &error)) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
        return kInputsFailed;
    }
    SweepJob job(&store, request);
    runJob(job, cmd);
    const SweepResult &result = job.result();
    const QStringList &problems = job.problems();
    const bool ok = !job.hasFailed();
    error = job.errorString();
    for (const QString &p : problems)
        printErr(p);
    if (!ok || interrupted.load()) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1")
                     .arg(ok ? QStringLiteral("interrupted") : error));
        return kInputsFailed;
    }
    for (const char *name : {"sweep.csv", "sweep.json", "recognition.png", "recognition.svg",
                             "misidentification.png", "misidentification.svg"})
        if (!OutputGuard::checkFile(QDir(parser.value(out)).filePath(QString::fromLatin1(name)),
                                    protectedFilesOf(store), &error)) {
            printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
            return kInputsFailed;
        }
    if (QFileInfo(parser.value(out)).exists() && !QFileInfo(parser.value(out)).isDir()) {
        printErr(QStringLiteral("markerlabel-cli sweep: --out %1 is a file, not a folder")
                     .arg(parser.value(out)));
        return kInputsFailed;
    }
    if (!Sweep::write(result, parser.value(out), &error) ||
        !SweepPlot::writeAll(result, parser.value(out), &error)) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
        return kInputsFailed;
    }
    if (const QString warning = result.truthWarning(); !warning.isEmpty())
        printErr(QStringLiteral("markerlabel-cli sweep: warning: %1").arg(warning));
    std::fputs(qPrintable(Sweep::toCsv(result)), stdout);
    printOut(result.recommended
                 ? QStringLiteral("recommended threshold: %1 (%2)")
                       .arg(*result.recommended, 0, 'f', 2)
                       .arg(result.recommendation)
                 : QStringLiteral("no threshold recommended: %1").arg(result.recommendation));
    printOut(
        QStringLiteral(
            "wrote sweep.csv, sweep.json, recognition.png/.svg, misidentification.png/.svg to %1")
            .arg(parser.value(out)));
    return problems.isEmpty() ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
