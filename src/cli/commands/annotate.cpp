#include "clicommon.h"
#include "progressprinter.h"

#include "detection/framedetector.h"
#include "files/outputguard.h"
#include "jobs/annotatepipeline.h"
#include "project/reportwriter.h"

#include <QFileInfo>
#include <QThread>

namespace markerlabel::cli {

namespace {
// The options, as --help lists them.
struct AnnotateFlags {
    QCommandLineOption project{QStringLiteral("project"),
                               QStringLiteral("Project file (created if missing)."),
                               QStringLiteral("FILE")};
    QCommandLineOption dictionary{
        QStringLiteral("dictionary"),
        QStringLiteral("OpenCV dictionary name (default DICT_ARUCO_ORIGINAL)."),
        QStringLiteral("NAME")};
    QCommandLineOption preset{QStringLiteral("preset"), QStringLiteral("Marker preset: rcll."),
                              QStringLiteral("NAME")};
    QCommandLineOption ids{QStringLiteral("ids"),
                           QStringLiteral("Whitelist of IDs, e.g. 0-249,1000."),
                           QStringLiteral("LIST")};
    QCommandLineOption jobs{QStringLiteral("jobs"),
                            QStringLiteral("Worker threads (default: all cores)."),
                            QStringLiteral("N")};
    QCommandLineOption report{QStringLiteral("report"),
                              QStringLiteral("Write the JSON report here."),
                              QStringLiteral("FILE")};
    QCommandLineOption resume{
        QStringLiteral("resume"),
        QStringLiteral("Only annotate frames not finished by an earlier run.")};
    QCommandLineOption every{QStringLiteral("every"),
                             QStringLiteral("Keep every N-th video frame or bag message of a "
                                            "topic (default 1)."),
                             QStringLiteral("N"), QStringLiteral("1")};
    QCommandLineOption topic{QStringLiteral("topic"),
                             QStringLiteral("ROS bags: import this image topic (repeat for "
                                            "several; default: every image topic)."),
                             QStringLiteral("NAME")};
    QCommandLineOption start{QStringLiteral("start"),
                             QStringLiteral("ROS bags: skip messages before T seconds from the "
                                            "bag's start."),
                             QStringLiteral("T")};
    QCommandLineOption end{QStringLiteral("end"),
                           QStringLiteral("ROS bags: skip messages after T seconds from the "
                                          "bag's start."),
                           QStringLiteral("T")};
    QCommandLineOption minSide{
        QStringLiteral("min-side"),
        QStringLiteral("Below this marker side in pixels (default 20), a read is labelled only "
                       "where its code fits "
                       "the cells clearly."),
        QStringLiteral("PX")};
    QCommandLineOption passes{
        QStringLiteral("passes"),
        QStringLiteral("robust (default): extra passes where markers look missed; "
                       "default: OpenCV's detector alone (on the frame and the half "
                       "image), for comparison."),
        QStringLiteral("WHICH")};
    QCommandLineOption detectorParams{
        QStringLiteral("detector-params"),
        QStringLiteral("The detector's tuned values from a JSON file (groups of fields as in "
                       "docs/detection.md). It replaces the whole recorded set: fields left "
                       "out take their defaults; --min-side, where given, wins over the file. "
                       "Recorded in the project: a later annotate without it keeps them."),
        QStringLiteral("FILE")};
    QCommandLineOption shard{
        QStringLiteral("shard"),
        QStringLiteral("Import only the i-th of n equal slices of the inputs (1-based; of a ROS "
                       "bag, a slice of its time), for parallel runs with one project each; "
                       "combine them with 'merge'."),
        QStringLiteral("i/n")};

    QCommandLineOption relabel{
        QStringLiteral("relabel"),
        QStringLiteral("Label a project's frames anew for the marker set given, though they were "
                       "labelled for another: their automatic labels of the old set go (labels "
                       "a person accepted or drew stay).")};

    QList<QCommandLineOption> all() const
    {
        return {project, dictionary, preset, ids,     jobs,   report,         resume, every,
                topic,   start,      end,    minSide, passes, detectorParams, shard,  relabel};
    }
};

// What the command line asks for, read before any project is opened.
struct AnnotateRequest {
    QStringList inputs;
    int threads = 1;
    int every = 1;
    std::optional<Shard> shard;
    QStringList topics;
    std::optional<double> start;
    std::optional<double> end;
    std::optional<MarkerSet> markers; // given explicitly; else the project's, else RCLL
    std::optional<int> minSide;
    QString passes;
    std::optional<DetectionParams> params;
    bool resume = false;
    bool relabel = false;
};

// The marker set the options name, or nullopt for none given (problem set on a bad one).
std::optional<MarkerSet> readMarkers(const QCommandLineParser &parser, const AnnotateFlags &f,
                                     QString *problem)
{
    const QString dictionaryName = parser.value(f.dictionary);
    if (!dictionaryName.isEmpty() && !isKnownDictionary(dictionaryName)) {
        *problem = QStringLiteral("unknown dictionary '%1'").arg(dictionaryName);
        return std::nullopt;
    }
    if (parser.isSet(f.preset)) {
        const std::optional<MarkerSet> markers = MarkerSet::preset(parser.value(f.preset));
        if (!markers) {
            *problem = QStringLiteral("unknown preset '%1' (known: %2)")
                           .arg(parser.value(f.preset),
                                MarkerSet::presetNames().join(QStringLiteral(", ")));
            return std::nullopt;
        }
        return dictionaryName.isEmpty() ? markers : MarkerSet(dictionaryName, markers->classes());
    }
    if (parser.isSet(f.ids)) {
        const std::optional<QList<int>> list = MarkerSet::parseIdList(parser.value(f.ids), problem);
        if (!list) {
            *problem = QStringLiteral("--ids: %1").arg(*problem);
            return std::nullopt;
        }
        const QString dictionary =
            dictionaryName.isEmpty() ? QStringLiteral("DICT_ARUCO_ORIGINAL") : dictionaryName;
        // An ID the dictionary does not have would be a class no marker can ever fill.
        const qsizetype size = allMarkerIds(dictionary).size();
        for (const int id : *list)
            if (id >= size) {
                *problem = QStringLiteral("--ids: %1 has the IDs 0-%2; %3 is none of them")
                               .arg(dictionary)
                               .arg(size - 1)
                               .arg(id);
                return std::nullopt;
            }
        return MarkerSet::fromIds(dictionary, *list);
    }
    if (!dictionaryName.isEmpty())
        return MarkerSet::fromIds(dictionaryName, allMarkerIds(dictionaryName));
    return std::nullopt;
}

// nullopt with the usage problem.
std::optional<AnnotateRequest> readRequest(const QCommandLineParser &parser, const AnnotateFlags &f,
                                           QString *problem)
{
    AnnotateRequest r;
    r.inputs = parser.positionalArguments();
    r.resume = parser.isSet(f.resume);
    r.relabel = parser.isSet(f.relabel);
    if (!parser.isSet(f.project))
        *problem = QStringLiteral("--project FILE is required");
    else if (r.inputs.isEmpty() && !r.resume && !QFileInfo::exists(parser.value(f.project)))
        *problem = QStringLiteral("give at least one INPUT (without one, an existing project is "
                                  "annotated again)");
    else if (parser.isSet(f.preset) && parser.isSet(f.ids))
        *problem = QStringLiteral("--preset and --ids exclude each other");
    if (!problem->isEmpty())
        return std::nullopt;
    bool ok = true;
    r.threads =
        parser.isSet(f.jobs) ? parser.value(f.jobs).toInt(&ok) : QThread::idealThreadCount();
    if (!ok || r.threads < 1)
        *problem = QStringLiteral("--jobs takes a positive integer");
    else if (r.every = parser.value(f.every).toInt(&ok); !ok || r.every < 1)
        *problem = QStringLiteral("--every takes a positive integer");
    else if (parser.isSet(f.shard) && !(r.shard = parseShard(parser.value(f.shard), problem)))
        *problem = QStringLiteral("--shard: %1").arg(*problem);
    if (!problem->isEmpty())
        return std::nullopt;
    r.topics = parser.values(f.topic);
    for (const auto &[option, value] : {std::pair{&f.start, &r.start}, std::pair{&f.end, &r.end}}) {
        if (!parser.isSet(*option))
            continue;
        *value = parser.value(*option).toDouble(&ok);
        if (!ok || **value < 0) {
            *problem = QStringLiteral("--%1 takes seconds from the bag's start, e.g. 12.5")
                           .arg(option->names().constFirst());
            return std::nullopt;
        }
    }
    if (r.start && r.end && *r.end < *r.start) {
        *problem = QStringLiteral("--end must not be before --start");
        return std::nullopt;
    }
    if (parser.isSet(f.minSide)) {
        r.minSide = parser.value(f.minSide).toInt(&ok);
        if (!ok || *r.minSide < 1 || *r.minSide > 10000) {
            *problem = QStringLiteral("--min-side takes a whole number of pixels from 1 to 10000");
            return std::nullopt;
        }
    }
    r.passes = parser.value(f.passes);
    if (r.resume && parser.isSet(f.detectorParams)) {
        *problem = QStringLiteral("--resume finishes an earlier run with its detector; give "
                                  "--detector-params without --resume to annotate anew");
        return std::nullopt;
    }
    if (parser.isSet(f.detectorParams) &&
        !(r.params = DetectionParams::fromFile(parser.value(f.detectorParams), problem))) {
        *problem = QStringLiteral("--detector-params: %1").arg(*problem);
        return std::nullopt;
    }
    r.markers = readMarkers(parser, f, problem);
    if (!problem->isEmpty())
        return std::nullopt;
    return r;
}

// The detector the request and the project ask for, recorded in the project; null on failure
// (said). `usage` tells a bad request from a project that cannot be written.
std::shared_ptr<const FrameDetector> detectorFor(ProjectStore &store, const AnnotateRequest &r,
                                                 bool *usage)
{
    const MarkerSet markers = r.markers.value_or(store.markerSetOrDefault());
    // Another marker set relabels every frame the project has: only when asked to.
    if (const std::optional<MarkerSet> before = store.markerSet();
        before && *before != markers && store.frameCount() > 0 && !r.relabel) {
        *usage = true;
        usageError(QStringLiteral("annotate"),
                   QStringLiteral("%1 is labelled for %2 (%3 classes); the marker set given "
                                  "(%4, %5 classes) would label its %6 frames anew and drop "
                                  "their automatic labels. Give --relabel for that, or annotate "
                                  "into another project")
                       .arg(store.filePath(), before->dictionary())
                       .arg(before->classes().size())
                       .arg(markers.dictionary())
                       .arg(markers.classes().size())
                       .arg(store.frameCount()));
        return nullptr;
    }
    // A record this build cannot read (damaged, or of a newer rule set) is never replaced by
    // defaults behind the person's back: only a parameter file given anew replaces it.
    QString recordProblem;
    const std::optional<QJsonObject> record = store.detectorRecord();
    std::optional<DetectorConfig> recorded =
        record ? DetectorConfig::fromJson(*record, &recordProblem) : std::nullopt;
    if (record && !recorded && !r.params) {
        *usage = true;
        usageError(QStringLiteral("annotate"),
                   QStringLiteral("%1: its detector record cannot be read (%2); give "
                                  "--detector-params FILE to replace it, or annotate into "
                                  "another project")
                       .arg(store.filePath(), recordProblem));
        return nullptr;
    }
    DetectorConfig config = recorded.value_or(DetectorConfig());
    config.markers = markers;
    if (r.params)
        config.params = *r.params;
    if (r.minSide)
        config.params.plain.minMarkerSide = *r.minSide;
    if (!r.passes.isEmpty())
        config.passes = r.passes;
    QString error;
    std::shared_ptr<const FrameDetector> detector = FrameDetector::create(config, &error);
    *usage = !detector;
    if (!detector) {
        usageError(QStringLiteral("annotate"), error);
        return nullptr;
    }
    const bool shardRecorded =
        !r.shard ||
        store.setSetting(QStringLiteral("shard"),
                         QStringLiteral("%1/%2").arg(r.shard->index).arg(r.shard->count));
    if (!store.setMarkerSet(markers) || !store.setDetectorConfig(config) || !shardRecorded) {
        printErr(QStringLiteral("markerlabel-cli annotate: cannot write %1: %2")
                     .arg(store.filePath(), store.lastError()));
        return nullptr;
    }
    return detector;
}

// Import → detect → sequences → suggestions, with the problems said as they come; then the
// report. Returns the exit code.
int annotate(ProjectStore &store, std::shared_ptr<const FrameDetector> detector,
             const AnnotateRequest &r, const QString &reportFile)
{
    AnnotatePipelineOptions steps;
    steps.inputs = r.inputs;
    steps.import.every = r.every;
    steps.import.shardIndex = r.shard ? r.shard->index : 1;
    steps.import.shardCount = r.shard ? r.shard->count : 1;
    steps.import.bagTopics = r.topics;
    steps.import.bagStartSeconds = r.start;
    steps.import.bagEndSeconds = r.end;
    steps.includeAnnotated = !r.resume;
    steps.threads = r.threads;
    AnnotatePipeline job(&store, std::move(detector), steps);
    QList<ReportProblem> problems;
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
    runJob(job, QStringLiteral("annotate"));
    const AnnotateSummary summary = job.summary();
    if (job.hasFailed()) {
        printErr(summary.storeError.isEmpty()
                     ? QStringLiteral("markerlabel-cli annotate: %1").arg(job.errorString())
                     : QStringLiteral("markerlabel-cli annotate: writing %1 failed: %2")
                           .arg(store.filePath(), summary.storeError));
        return kInputsFailed;
    }
    QString error;
    if (!reportFile.isEmpty() &&
        (!OutputGuard::checkFile(reportFile, protectedFilesOf(store, r.inputs), &error) ||
         !ReportWriter::write(ReportWriter::build(store, problems), reportFile, &error))) {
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
    if (summary.changedImages > 0)
        printOut(QStringLiteral("%1 frames a person had reviewed have another image now: detected "
                                "anew, flagged image_changed and back in review")
                     .arg(summary.changedImages));
    if (job.isCancelled())
        return kInputsFailed;
    return problems.isEmpty() && failedThisRun == 0 ? kOk : kInputsFailed;
}
} // namespace

int runAnnotate(const QStringList &args)
{
    const QString cmd = QStringLiteral("annotate");
    const AnnotateFlags flags;
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("INPUT"),
                                 QStringLiteral("Folders, images, videos or ROS bags (a rosbag2 "
                                                "folder, .mcap, .db3, .bag) to import; without "
                                                "one, the project's frames are annotated again "
                                                "(images changed since are labelled anew)."),
                                 QStringLiteral("[INPUT...]"));
    for (const QCommandLineOption &o : flags.all())
        parser.addOption(o);
    if (int code =
            parse(parser, cmd,
                  QStringLiteral(
                      "Import frames into a project and label every marker ArUco detection finds."),
                  args);
        code >= 0)
        return code;
    QString problem;
    const std::optional<AnnotateRequest> request = readRequest(parser, flags, &problem);
    if (!request)
        return usageError(cmd, problem);
    ProjectStore store;
    QString error;
    const bool existed = QFileInfo::exists(parser.value(flags.project));
    if (!store.open(parser.value(flags.project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kInputsFailed;
    }
    // Before any work: a report over the project or an input would destroy what it reports on.
    const QString reportFile = parser.value(flags.report);
    if (!reportFile.isEmpty() &&
        !OutputGuard::checkFile(reportFile, {store.filePath(), request->inputs, {}}, &error)) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kUsage;
    }
    bool usage = false;
    std::shared_ptr<const FrameDetector> detector = detectorFor(store, *request, &usage);
    if (!detector) {
        discardIfEmptyAndNew(store, existed);
        return usage ? kUsage : kInputsFailed;
    }
    const int code = annotate(store, std::move(detector), *request, reportFile);
    discardIfEmptyAndNew(store, existed); // no input could be imported: no project to show for it
    return code;
}

} // namespace markerlabel::cli
