#include "clicommon.h"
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

// nullopt with the usage problem.
std::optional<SweepRequest> readRequest(const QCommandLineParser &parser, const SweepFlags &f,
                                        QString *problem)
{
    if (!parser.isSet(f.project) || !parser.isSet(f.out)) {
        *problem = QStringLiteral("--project FILE and --out DIR are required");
        return std::nullopt;
    }
    if (parser.isSet(f.model) == parser.isSet(f.predictions)) {
        *problem = QStringLiteral("give exactly one of --model and --predictions");
        return std::nullopt;
    }
    SweepRequest request;
    request.model = parser.value(f.model);
    request.predictionsDir = parser.value(f.predictions);
    if (parser.isSet(f.exportDir)) {
        request.frames = SweepFrames::Export;
        request.exportDir = parser.value(f.exportDir);
    } else if (const auto which = fromKeyword<SweepFrames>(parser.value(f.frames))) {
        request.frames = *which;
    } else {
        *problem = QStringLiteral("--frames takes %1").arg(keywordList<SweepFrames>());
        return std::nullopt;
    }
    const std::optional<QList<double>> values =
        Sweep::parseThresholds(parser.value(f.thresholds), problem);
    if (!values)
        return std::nullopt;
    request.options.thresholds = *values;
    if (parser.isSet(f.ceiling)) {
        bool ok = false;
        const double rate = parser.value(f.ceiling).toDouble(&ok);
        if (!ok || rate < 0 || rate > 1) {
            *problem = QStringLiteral("--max-misidentification takes a rate from 0 to 1");
            return std::nullopt;
        }
        request.options.maxMisidentification = rate;
    }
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
    const QString cmd = QStringLiteral("sweep");
    const SweepFlags flags;
    QCommandLineParser parser;
    for (const QCommandLineOption &o : flags.all())
        parser.addOption(o);
    if (int code =
            parse(parser, cmd,
                  QStringLiteral(
                      "Recognition and misidentification rates against the confidence threshold, "
                      "next to the OpenCV baseline."),
                  args);
        code >= 0)
        return code;
    QString error;
    const std::optional<SweepRequest> request = readRequest(parser, flags, &error);
    if (!request)
        return usageError(cmd, error);
    ProjectStore store;
    if (!store.open(parser.value(flags.project), ProjectStore::OpenMode::OpenExisting, &error)) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
        return kInputsFailed;
    }
    SweepJob job(&store, *request);
    runJob(job, cmd);
    const SweepResult &result = job.result();
    for (const QString &p : job.problems())
        printErr(p);
    if (job.hasFailed() || interrupted.load()) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1")
                     .arg(job.hasFailed() ? job.errorString() : QStringLiteral("interrupted")));
        return kInputsFailed;
    }
    const QString out = parser.value(flags.out);
    if (!writeResults(store, result, out, &error)) {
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
            .arg(out));
    return job.problems().isEmpty() ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
