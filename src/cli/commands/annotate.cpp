#include "clicommon.h"
#include "progressprinter.h"

#include "detection/framedetector.h"
#include "files/outputguard.h"
#include "jobs/annotatepipeline.h"
#include "project/reportwriter.h"

#include <QThread>

namespace markerlabel::cli {

int runAnnotate(const QStringList &args)
{
    const QString cmd = QStringLiteral("annotate");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("INPUT"),
                                 QStringLiteral("Folders, images or videos to import."),
                                 QStringLiteral("INPUT..."));
    const QCommandLineOption project(QStringLiteral("project"),
                                     QStringLiteral("Project file (created if missing)."),
                                     QStringLiteral("FILE"));
    const QCommandLineOption dictionary(
        QStringLiteral("dictionary"),
        QStringLiteral("OpenCV dictionary name (default DICT_ARUCO_ORIGINAL)."),
        QStringLiteral("NAME"));
    const QCommandLineOption preset(QStringLiteral("preset"),
                                    QStringLiteral("Marker preset: rcll."), QStringLiteral("NAME"));
    const QCommandLineOption ids(QStringLiteral("ids"),
                                 QStringLiteral("Whitelist of IDs, e.g. 0-249,1000."),
                                 QStringLiteral("LIST"));
    const QCommandLineOption jobs(QStringLiteral("jobs"),
                                  QStringLiteral("Worker threads (default: all cores)."),
                                  QStringLiteral("N"));
    const QCommandLineOption report(QStringLiteral("report"),
                                    QStringLiteral("Write the JSON report here."),
                                    QStringLiteral("FILE"));
    const QCommandLineOption resume(
        QStringLiteral("resume"),
        QStringLiteral("Only annotate frames not finished by an earlier run."));
    const QCommandLineOption every(QStringLiteral("every"),
                                   QStringLiteral("Keep every N-th video frame (default 1)."),
                                   QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption minSide(
        QStringLiteral("min-side"),
        QStringLiteral("Below this marker side in pixels (default 20), a read is labelled only "
                       "where its code fits "
                       "the cells clearly."),
        QStringLiteral("PX"));
    const QCommandLineOption passes(
        QStringLiteral("passes"),
        QStringLiteral("robust (default): extra passes where markers look missed; "
                       "default: plain OpenCV, for comparison."),
        QStringLiteral("WHICH"));
    const QCommandLineOption shard(
        QStringLiteral("shard"),
        QStringLiteral("Import only the i-th of n equal slices of the inputs (1-based), for "
                       "parallel runs with one project each; combine them with 'merge'."),
        QStringLiteral("i/n"));
    for (const auto &o :
         {project, dictionary, preset, ids, jobs, report, resume, every, minSide, passes, shard})
        parser.addOption(o);
    if (int code =
            parse(parser, cmd,
                  QStringLiteral(
                      "Import frames into a project and label every marker ArUco detection finds."),
                  args);
        code >= 0)
        return code;
    if (!parser.isSet(project))
        return usageError(cmd, QStringLiteral("--project FILE is required"));
    if (parser.positionalArguments().isEmpty() && !parser.isSet(resume))
        return usageError(cmd, QStringLiteral("give at least one INPUT (or --resume)"));
    if (parser.isSet(preset) && parser.isSet(ids))
        return usageError(cmd, QStringLiteral("--preset and --ids exclude each other"));
    int threads = QThread::idealThreadCount();
    if (parser.isSet(jobs)) {
        bool ok = false;
        threads = parser.value(jobs).toInt(&ok);
        if (!ok || threads < 1)
            return usageError(cmd, QStringLiteral("--jobs takes a positive integer"));
    }
    bool ok = false;
    const int everyN = parser.value(every).toInt(&ok);
    if (!ok || everyN < 1)
        return usageError(cmd, QStringLiteral("--every takes a positive integer"));
    Shard slice;
    if (parser.isSet(shard)) {
        QString shardError;
        const std::optional<Shard> parsed = parseShard(parser.value(shard), &shardError);
        if (!parsed)
            return usageError(cmd, QStringLiteral("--shard: %1").arg(shardError));
        slice = *parsed;
    }

    // The marker set: explicit options win; otherwise what the project has; otherwise RCLL.
    std::optional<MarkerSet> markers;
    const QString dictionaryName = parser.value(dictionary);
    if (!dictionaryName.isEmpty() && !isKnownDictionary(dictionaryName))
        return usageError(cmd, QStringLiteral("unknown dictionary '%1'").arg(dictionaryName));
    if (parser.isSet(preset)) {
        markers = MarkerSet::preset(parser.value(preset));
        if (!markers)
            return usageError(cmd, QStringLiteral("unknown preset '%1' (known: %2)")
                                       .arg(parser.value(preset),
                                            MarkerSet::presetNames().join(QStringLiteral(", "))));
        if (!dictionaryName.isEmpty())
            markers = MarkerSet(dictionaryName, markers->classes());
    } else if (parser.isSet(ids)) {
        QString error;
        const std::optional<QList<int>> list = MarkerSet::parseIdList(parser.value(ids), &error);
        if (!list)
            return usageError(cmd, QStringLiteral("--ids: %1").arg(error));
        markers = MarkerSet::fromIds(
            dictionaryName.isEmpty() ? QStringLiteral("DICT_ARUCO_ORIGINAL") : dictionaryName,
            *list);
    } else if (!dictionaryName.isEmpty()) {
        markers = MarkerSet::fromIds(dictionaryName, allMarkerIds(dictionaryName));
    }

    ProjectStore store;
    QString error;
    if (!store.open(parser.value(project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kInputsFailed;
    }
    // Before any work: a report over the project or an input would destroy what it reports on.
    if (parser.isSet(report) &&
        !OutputGuard::checkFile(parser.value(report),
                                {store.filePath(), parser.positionalArguments(), {}}, &error)) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kUsage;
    }
    if (!markers)
        markers = store.markerSetOrDefault();
    DetectorConfig config = store.detectorConfig().value_or(DetectorConfig());
    config.markers = *markers;
    if (parser.isSet(minSide)) {
        config.minMarkerSide = parser.value(minSide).toInt(&ok);
        if (!ok || config.minMarkerSide < 1)
            return usageError(cmd, QStringLiteral("--min-side takes a positive integer"));
    }
    if (parser.isSet(passes))
        config.passes = parser.value(passes);
    std::shared_ptr<const FrameDetector> detector = FrameDetector::create(config, &error);
    if (!detector)
        return usageError(cmd, error);
    if (!store.setMarkerSet(*markers) || !store.setDetectorConfig(config)) {
        printErr(QStringLiteral("markerlabel-cli annotate: cannot write %1: %2")
                     .arg(store.filePath(), store.lastError()));
        return kInputsFailed;
    }

    QList<ReportProblem> problems;
    if (parser.isSet(shard) &&
        !store.setSetting(QStringLiteral("shard"),
                          QStringLiteral("%1/%2").arg(slice.index).arg(slice.count))) {
        printErr(QStringLiteral("markerlabel-cli annotate: cannot write %1: %2")
                     .arg(store.filePath(), store.lastError()));
        return kInputsFailed;
    }
    AnnotatePipelineOptions steps;
    steps.inputs = parser.positionalArguments();
    steps.import.every = everyN;
    steps.import.shardIndex = slice.index;
    steps.import.shardCount = slice.count;
    steps.includeAnnotated = !parser.isSet(resume);
    steps.threads = threads;
    AnnotatePipeline job(&store, detector, steps);
    int failedThisRun = 0;
    QObject::connect(&job, &AnnotatePipeline::framesImported, &job, [&] {
        const ImportResult &imported = job.imported().result;
        for (const ImportProblem &p : imported.problems) {
            printErr(QStringLiteral("%1: %2").arg(p.file, p.message));
            problems.append({p.file, p.message});
        }
        for (const QString &note : imported.notes)
            printErr(note);
    });
    QObject::connect(&job, &AnnotatePipeline::frameFailed, &job,
                     [&](const QString &name, const QString &message) {
                         printErr(QStringLiteral("%1: %2").arg(name, message));
                         ++failedThisRun;
                     });
    runJob(job, cmd);
    if (job.hasFailed() && job.summary().storeError.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(job.errorString()));
        return kInputsFailed;
    }
    const AnnotateSummary summary = job.summary();
    if (!summary.storeError.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli annotate: writing %1 failed: %2")
                     .arg(store.filePath(), summary.storeError));
        return kInputsFailed;
    }
    if (parser.isSet(report) &&
        (!OutputGuard::checkFile(parser.value(report),
                                 protectedFilesOf(store, parser.positionalArguments()), &error) ||
         !ReportWriter::write(ReportWriter::build(store, problems), parser.value(report),
                              &error))) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kInputsFailed;
    }
    printOut(QStringLiteral("annotated %1 frames (%2 labels), %3 failed%4%5")
                 .arg(summary.processed)
                 .arg(summary.labels)
                 .arg(summary.failed)
                 .arg(problems.isEmpty()
                          ? QString()
                          : QStringLiteral("; %1 inputs could not be imported (named above)")
                                .arg(problems.size()))
                 .arg(job.isCancelled() ? QStringLiteral("; interrupted: run again with --resume")
                                        : QString()));
    if (job.isCancelled())
        return kInputsFailed;
    return problems.isEmpty() && failedThisRun == 0 ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
