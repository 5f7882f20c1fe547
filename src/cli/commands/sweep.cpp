#include "clicommon.h"
#include "commandline.h"
#include "progressprinter.h"

#include "evaluation/sweepplot.h"
#include "files/outputguard.h"
#include "jobs/sweepjob.h"

#include <QDir>
#include <QFileInfo>

#include <cstdio>

namespace markerlabel::cli {

namespace {
// The options, as --help lists them.
struct SweepFlags {
    QCommandLineOption project{QStringLiteral("project"), QStringLiteral("Project file."),
                               QStringLiteral("FILE")};
    QCommandLineOption model{QStringLiteral("model"),
                             QStringLiteral("Ultralytics ONNX export (detect, pose or OBB)."),
                             QStringLiteral("M.onnx")};
    QCommandLineOption predictions{
        QStringLiteral("predictions"),
        QStringLiteral("Folder of 'yolo predict save_txt=True save_conf=True' files."),
        QStringLiteral("DIR")};
    QCommandLineOption frames{
        QStringLiteral("frames"),
        QStringLiteral("test (default: reviewed frames of the test split) or reviewed."),
        QStringLiteral("WHICH"), QStringLiteral("test")};
    QCommandLineOption exportDir{QStringLiteral("export"),
                                 QStringLiteral("The test split of this export."),
                                 QStringLiteral("DIR")};
    QCommandLineOption thresholds{QStringLiteral("thresholds"),
                                  QStringLiteral("FROM:TO:STEP (default 0.3:0.8:0.1)."),
                                  QStringLiteral("RANGE"), QStringLiteral("0.3:0.8:0.1")};
    QCommandLineOption ceiling{
        QStringLiteral("max-misidentification"),
        QStringLiteral("Recommend the threshold with the best recognition under this rate."),
        QStringLiteral("RATE")};
    QCommandLineOption out{QStringLiteral("out"),
                           QStringLiteral("Folder for sweep.csv, sweep.json and the plots."),
                           QStringLiteral("DIR")};

    QList<QCommandLineOption> all() const
    {
        return {project, model, predictions, frames, exportDir, thresholds, ceiling, out};
    }
};

// The request from the command line; the problems are kept in `line`.
SweepRequest readRequest(CommandLine &line, const SweepFlags &f)
{
    line.require({f.project, f.out});
    if (line.isSet(f.model) == line.isSet(f.predictions))
        line.fail(QStringLiteral("give exactly one of --model and --predictions"));
    SweepRequest request;
    request.model = line.value(f.model);
    request.predictionsDir = line.value(f.predictions);
    if (line.isSet(f.exportDir)) {
        request.frames = SweepFrames::Export;
        request.exportDir = line.value(f.exportDir);
    } else {
        request.frames = line.keyword<SweepFrames>(f.frames);
    }
    QString problem;
    if (const auto values = Sweep::parseThresholds(line.value(f.thresholds), &problem))
        request.options.thresholds = *values;
    else
        line.fail(problem);
    if (line.isSet(f.ceiling))
        request.options.maxMisidentification = line.number(f.ceiling, 0, 1, true);
    return request;
}

// sweep.csv, sweep.json and the plots into `out`, never over the project or its frames.
bool writeResults(const ProjectStore &store, const SweepResult &result, const QString &out,
                  QString *error)
{
    for (const char *name : {"sweep.csv", "sweep.json", "recognition.png", "recognition.svg",
                             "misidentification.png", "misidentification.svg"})
        if (!OutputGuard::checkFile(QDir(out).filePath(QString::fromLatin1(name)),
                                    protectedFilesOf(store), error))
            return false;
    if (QFileInfo(out).exists() && !QFileInfo(out).isDir()) {
        *error = QStringLiteral("--out %1 is a file, not a folder").arg(out);
        return false;
    }
    return Sweep::write(result, out, error) && SweepPlot::writeAll(result, out, error);
}
} // namespace

int runSweep(const QStringList &args)
{
    const SweepFlags flags;
    CommandLine line(QStringLiteral("sweep"), flags.all());
    if (int code = line.parse(QStringLiteral("Recognition and misidentification rates against "
                                             "the confidence threshold, next to the OpenCV "
                                             "baseline."),
                              args);
        code >= 0)
        return code;
    const SweepRequest request = readRequest(line, flags);
    if (line.hasProblem())
        return line.usageError();
    ProjectStore store;
    if (!line.openProject(flags.project, store))
        return kInputsFailed;
    SweepJob job(&store, request);
    runJob(job, QStringLiteral("sweep"));
    const SweepResult &result = job.result();
    for (const QString &p : job.problems())
        printErr(p);
    if (job.hasFailed() || interrupted.load())
        return line.inputsFailed(job.hasFailed() ? job.errorString()
                                                 : QStringLiteral("interrupted"));
    const QString out = line.value(flags.out);
    if (QString error; !writeResults(store, result, out, &error))
        return line.inputsFailed(error);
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
            .arg(out));
    return job.problems().isEmpty() ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
