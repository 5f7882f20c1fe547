#include "cliapp.h"

#include "progressprinter.h"

#include "demo/demogenerator.h"
#include "export/datasetexporter.h"
#include "export/yoloimporter.h"
#include "files/outputguard.h"
#include "evaluation/sweepplot.h"
#include "evaluation/sweeprunner.h"
#include "detection/framedetector.h"
#include "jobs/annotatejob.h"
#include "media/duplicatefinder.h"
#include "media/importer.h"
#include "project/projectstore.h"
#include "project/reportwriter.h"
#include "review/neighboursuggester.h"
#include "review/sequencebuilder.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QEventLoop>
#include <QJsonDocument>
#include <QJsonObject>
#include <QThread>
#include <QSaveFile>
#include <QSet>
#include <QTimer>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace markerlabel {

namespace {
constexpr int kOk = 0;
constexpr int kInputsFailed = 1;
constexpr int kUsage = 2;

std::atomic<bool> interrupted{false};

// While the manual page is made, help texts are collected here instead of printed.
QString *helpCapture = nullptr;

void printErr(const QString &text) { std::fprintf(stderr, "%s\n", qPrintable(text)); }
void printOut(const QString &text) { std::fprintf(stdout, "%s\n", qPrintable(text)); }

int usageError(const QString &command, const QString &message)
{
    printErr(QStringLiteral("markerlabel-cli %1: %2").arg(command, message));
    printErr(QStringLiteral("Try 'markerlabel-cli %1 --help'.").arg(command));
    return kUsage;
}

// Parses `args` (starting with the subcommand). Returns -1 to go on, or an exit code.
int parse(QCommandLineParser &parser, const QString &command, const QString &description, const QStringList &args)
{
    parser.setApplicationDescription(description);
    const QCommandLineOption help(QStringList{QStringLiteral("h"), QStringLiteral("help")},
                                  QStringLiteral("Show this help."));
    parser.addOption(help);
    QStringList withProgram = args;
    withProgram[0] = QStringLiteral("markerlabel-cli %1").arg(command);
    if (!parser.parse(withProgram))
        return usageError(command, parser.errorText());
    if (parser.isSet(help)) {
        // Qt names the program by argv[0]; the usage line should name the command.
        QString text = parser.helpText();
        const qsizetype firstLineEnd = text.indexOf(u'\n');
        const QString firstLine = text.left(firstLineEnd);
        const qsizetype options = firstLine.indexOf(QLatin1String(" [options]"));
        if (firstLine.startsWith(QLatin1String("Usage: ")) && options > 0)
            text.replace(0, options, QStringLiteral("Usage: markerlabel-cli %1").arg(command));
        if (helpCapture)
            *helpCapture = text;
        else
            printOut(text.trimmed());
        return kOk;
    }
    return -1;
}

// What a command must never write over: the project, its inputs, its frames.
ProtectedFiles protectedFilesOf(const ProjectStore &store, const QStringList &inputs = {})
{
    ProtectedFiles files{store.filePath(), inputs, {}};
    for (const Frame &f : store.frames())
        files.frames << store.absolutePath(f.path);
    return files;
}

// A project this command created and then put nothing into is removed again: a failed command
// must not leave an empty project behind that looks like a result.
void discardIfEmptyAndNew(ProjectStore &store, bool existedBefore)
{
    if (existedBefore || !store.isOpen() || store.frameCount() > 0)
        return;
    const QString file = store.filePath();
    store.close();
    for (const char *suffix : {"", "-wal", "-shm", "-journal"})
        QFile::remove(file + QLatin1String(suffix));
}

// Commands that only read take no write lock (the window may have the project open) and work in a
// read-only folder; a project of an older schema is opened for writing once to migrate it. A
// damaged file is refused as for writers.
bool openForReading(ProjectStore &store, const QString &file, QString *error)
{
    if (!store.open(file, ProjectStore::OpenMode::ReadOnly, error)) {
        if (!error->contains(QLatin1String("schema version")))
            return false;
        if (!store.open(file, ProjectStore::OpenMode::OpenExisting, error))
            return false;
    }
    QString problem;
    if (!store.quickCheck(&problem)) {
        *error = QStringLiteral("project %1 is damaged (SQLite reports: %2); it was not changed. Restore a backup, or "
                                "recover what is readable with: sqlite3 %1 .recover")
                     .arg(store.filePath(), problem);
        store.close();
        return false;
    }
    return true;
}

void printSummary(const ProjectStore &store)
{
    const ProjectCounts c = store.counts();
    printOut(QStringLiteral("project:       %1").arg(store.filePath()));
    printOut(QStringLiteral("frames:        %1 (%2 annotated, %3 failed, %4 pending)")
                 .arg(c.frames).arg(c.done).arg(c.failed).arg(c.pending));
    printOut(QStringLiteral("labels:        %1").arg(c.labels));
    printOut(QStringLiteral("ignored:       %1 markers outside the whitelist").arg(c.ignoredMarkers));
    printOut(QStringLiteral("needs review:  %1 frames").arg(c.needsReview));
    printOut(QStringLiteral("sequences:     %1").arg(c.sequences));
}

int runDemo(const QStringList &args)
{
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("DIR"), QStringLiteral("Folder to write the demo set into."));
    const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("Random seed (default 1)."),
                                  QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption backgrounds(
        QStringLiteral("backgrounds"),
        QStringLiteral("Render camera-like evaluation frames over the photographs in FOLDER (repeatable), "
                       "e.g. /usr/share/doc/opencv-doc/examples/data."),
        QStringLiteral("FOLDER"));
    const QCommandLineOption count(QStringLiteral("frames"), QStringLiteral("Stills in the camera-like set (default 120)."),
                                   QStringLiteral("N"), QStringLiteral("120"));
    parser.addOption(seed);
    parser.addOption(backgrounds);
    parser.addOption(count);
    if (int code = parse(parser, QStringLiteral("demo"),
                         QStringLiteral("Render a deterministic synthetic RCLL marker set with ground truth."), args);
        code >= 0)
        return code;
    if (parser.positionalArguments().size() != 1)
        return usageError(QStringLiteral("demo"), QStringLiteral("give exactly one DIR"));
    bool ok = false;
    const quint64 seedValue = parser.value(seed).toULongLong(&ok);
    if (!ok)
        return usageError(QStringLiteral("demo"), QStringLiteral("--seed takes a non-negative integer"));
    const int frameCount = parser.value(count).toInt(&ok);
    if (!ok || frameCount < 0 || frameCount > 100000)
        return usageError(QStringLiteral("demo"), QStringLiteral("--frames takes a count from 0 to 100000"));
    const QString dir = parser.positionalArguments().first();
    ProgressPrinter progress(QStringLiteral("demo"));
    auto report = [&](int done, int total) { progress.update(done, total); };
    QString error;
    QList<DemoFrame> frames;
    if (parser.isSet(backgrounds)) {
        CameraSetOptions options;
        options.seed = seedValue;
        options.frames = frameCount;
        for (const QString &folder : parser.values(backgrounds)) {
            const QStringList photos = DemoGenerator::backgroundPhotos(folder);
            if (photos.isEmpty()) {
                printErr(QStringLiteral("markerlabel-cli demo: %1 holds no photograph to use as a background "
                                        "(JPEG or PNG, at least 320x320)").arg(folder));
                return kInputsFailed;
            }
            options.backgrounds << photos;
        }
        frames = DemoGenerator::generateCameraSet(dir, options, &error, report);
    } else {
        DemoOptions options;
        options.seed = seedValue;
        frames = DemoGenerator::generate(dir, options, &error, report);
    }
    progress.finish();
    if (frames.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli demo: %1").arg(error));
        return kInputsFailed;
    }
    printOut(QStringLiteral("wrote %1 frames and ground_truth.json to %2").arg(frames.size()).arg(dir));
    return kOk;
}

int runAnnotate(const QStringList &args)
{
    const QString cmd = QStringLiteral("annotate");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("INPUT"), QStringLiteral("Folders, images or videos to import."),
                                 QStringLiteral("INPUT..."));
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file (created if missing)."),
                                     QStringLiteral("FILE"));
    const QCommandLineOption dictionary(QStringLiteral("dictionary"),
                                        QStringLiteral("OpenCV dictionary name (default DICT_ARUCO_ORIGINAL)."),
                                        QStringLiteral("NAME"));
    const QCommandLineOption preset(QStringLiteral("preset"), QStringLiteral("Marker preset: rcll."),
                                    QStringLiteral("NAME"));
    const QCommandLineOption ids(QStringLiteral("ids"), QStringLiteral("Whitelist of IDs, e.g. 0-249,1000."),
                                 QStringLiteral("LIST"));
    const QCommandLineOption jobs(QStringLiteral("jobs"), QStringLiteral("Worker threads (default: all cores)."),
                                  QStringLiteral("N"));
    const QCommandLineOption report(QStringLiteral("report"), QStringLiteral("Write the JSON report here."),
                                    QStringLiteral("FILE"));
    const QCommandLineOption resume(QStringLiteral("resume"),
                                    QStringLiteral("Only annotate frames not finished by an earlier run."));
    const QCommandLineOption every(QStringLiteral("every"), QStringLiteral("Keep every N-th video frame (default 1)."),
                                   QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption minSide(QStringLiteral("min-side"),
                                     QStringLiteral("Below this marker side in pixels (default 20), a read is labelled only where its code fits "
                                                    "the cells clearly."),
                                     QStringLiteral("PX"));
    const QCommandLineOption passes(QStringLiteral("passes"),
                                    QStringLiteral("robust (default): extra passes where markers look missed; "
                                                   "default: plain OpenCV, for comparison."),
                                    QStringLiteral("WHICH"));
    const QCommandLineOption shard(QStringLiteral("shard"),
                                   QStringLiteral("Import only the i-th of n equal slices of the inputs (1-based), for "
                                                  "parallel runs with one project each; combine them with 'merge'."),
                                   QStringLiteral("i/n"));
    for (const auto &o : {project, dictionary, preset, ids, jobs, report, resume, every, minSide, passes, shard})
        parser.addOption(o);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Import frames into a project and label every marker ArUco detection finds."),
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
                                       .arg(parser.value(preset), MarkerSet::presetNames().join(QStringLiteral(", "))));
        if (!dictionaryName.isEmpty())
            markers = MarkerSet(dictionaryName, markers->classes());
    } else if (parser.isSet(ids)) {
        QString error;
        const std::optional<QList<int>> list = MarkerSet::parseIdList(parser.value(ids), &error);
        if (!list)
            return usageError(cmd, QStringLiteral("--ids: %1").arg(error));
        markers = MarkerSet::fromIds(dictionaryName.isEmpty() ? QStringLiteral("DICT_ARUCO_ORIGINAL") : dictionaryName, *list);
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
    if (parser.isSet(report)
        && !OutputGuard::checkFile(parser.value(report), {store.filePath(), parser.positionalArguments(), {}}, &error)) {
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
        printErr(QStringLiteral("markerlabel-cli annotate: cannot write %1: %2").arg(store.filePath(), store.lastError()));
        return kInputsFailed;
    }

    QList<ReportProblem> problems;
    if (!parser.positionalArguments().isEmpty()) {
        ImportOptions importOptions;
        importOptions.every = everyN;
        importOptions.framesDir = store.framesDir();
        importOptions.skipDir = store.framesDir();
        importOptions.videoFolders = store.videoFrameFolders();
        importOptions.shardIndex = slice.index;
        importOptions.shardCount = slice.count;
        if (parser.isSet(shard)
            && !store.setSetting(QStringLiteral("shard"), QStringLiteral("%1/%2").arg(slice.index).arg(slice.count))) {
            printErr(QStringLiteral("markerlabel-cli annotate: cannot write %1: %2").arg(store.filePath(), store.lastError()));
            return kInputsFailed;
        }
        ProgressPrinter importProgress(QStringLiteral("import"));
        ImportResult imported = Importer(importOptions).collect(
            parser.positionalArguments(), [&](int done, int total, const QString &) {
                importProgress.update(done, total);
                return !interrupted.load();
            });
        importProgress.finish();
        for (const ImportProblem &p : imported.problems) {
            printErr(QStringLiteral("%1: %2").arg(p.file, p.message));
            problems.append({p.file, p.message});
        }
        QStringList existing;
        for (const Frame &f : store.frames())
            existing << store.absolutePath(f.path);
        const QList<NewFrame> fresh = DuplicateFinder::withoutDuplicates(existing, imported.frames, &imported.notes);
        for (const QString &note : imported.notes)
            printErr(note);
        if (store.addFrames(fresh, &error) == 0 && !fresh.isEmpty() && !error.isEmpty()) {
            printErr(QStringLiteral("markerlabel-cli annotate: cannot add frames to %1: %2").arg(store.filePath(), error));
            return kInputsFailed;
        }
    }

    const QList<Frame> todo = store.framesToAnnotate(!parser.isSet(resume));
    AnnotateJob job(&store, detector, todo, threads);
    ProgressPrinter progress(QStringLiteral("annotate"));
    QEventLoop loop;
    int failedThisRun = 0;
    QObject::connect(&job, &AnnotateJob::progress, &loop, [&](int done, int total) { progress.update(done, total); });
    QObject::connect(&job, &AnnotateJob::frameFailed, &loop, [&](const QString &name, const QString &message) {
        progress.finish();
        printErr(QStringLiteral("%1: %2").arg(name, message));
        ++failedThisRun;
    });
    QObject::connect(&job, &AnnotateJob::finished, &loop, &QEventLoop::quit);
    QTimer interruptPoll;
    QObject::connect(&interruptPoll, &QTimer::timeout, &loop, [&] {
        if (interrupted.load())
            job.cancel();
    });
    interruptPoll.start(100);
    QTimer::singleShot(0, &job, &AnnotateJob::start);
    loop.exec();
    progress.finish();

    const AnnotateSummary summary = job.summary();
    if (!summary.storeError.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli annotate: writing %1 failed: %2").arg(store.filePath(), summary.storeError));
        return kInputsFailed;
    }
    if (parser.isSet(report)
        && (!OutputGuard::checkFile(parser.value(report), protectedFilesOf(store, parser.positionalArguments()), &error)
            || !ReportWriter::write(ReportWriter::build(store, problems), parser.value(report), &error))) {
        printErr(QStringLiteral("markerlabel-cli annotate: %1").arg(error));
        return kInputsFailed;
    }
    printOut(QStringLiteral("annotated %1 frames (%2 labels), %3 failed%4%5")
                 .arg(summary.processed)
                 .arg(summary.labels)
                 .arg(summary.failed)
                 .arg(problems.isEmpty() ? QString()
                                         : QStringLiteral("; %1 inputs could not be imported (named above)").arg(problems.size()))
                 .arg(summary.cancelled ? QStringLiteral("; interrupted: run again with --resume") : QString()));
    if (summary.cancelled)
        return kInputsFailed;
    return problems.isEmpty() && failedThisRun == 0 ? kOk : kInputsFailed;
}

int runMerge(const QStringList &args)
{
    const QString cmd = QStringLiteral("merge");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("PART"), QStringLiteral("Projects to merge, e.g. the shards of a parallel run."),
                                 QStringLiteral("PART..."));
    const QCommandLineOption project(QStringLiteral("project"),
                                     QStringLiteral("Project to merge into (created if missing)."), QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Merge projects (the shards of 'annotate --shard i/n') into one, then find sequences "
                                        "and neighbour suggestions across them."),
                         args);
        code >= 0)
        return code;
    if (!parser.isSet(project))
        return usageError(cmd, QStringLiteral("--project FILE is required"));
    if (parser.positionalArguments().isEmpty())
        return usageError(cmd, QStringLiteral("give at least one PART project"));
    ProjectStore store;
    QString error;
    const bool existed = QFileInfo::exists(parser.value(project));
    if (!store.open(parser.value(project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli merge: %1").arg(error));
        return kInputsFailed;
    }
    int failures = 0;
    QSet<int> shardsSeen;
    int shardCount = 0;
    for (const QString &part : parser.positionalArguments()) {
        MergeSummary merged;
        if (!store.mergeFrom(part, &merged, &error)) {
            printErr(QStringLiteral("%1: %2").arg(part, error));
            ++failures;
            continue;
        }
        if (const std::optional<Shard> shard = parseShard(merged.shard, nullptr)) {
            shardsSeen.insert(shard->index);
            shardCount = std::max(shardCount, shard->count);
        }
        printOut(QStringLiteral("%1: %2 frames, %3 labels%4")
                     .arg(part)
                     .arg(merged.frames)
                     .arg(merged.labels)
                     .arg(merged.duplicates ? QStringLiteral(" (%1 frames were already there)").arg(merged.duplicates) : QString()));
    }
    QStringList missing;
    for (int i = 1; i <= shardCount; ++i)
        if (!shardsSeen.contains(i))
            missing << QStringLiteral("%1/%2").arg(i).arg(shardCount);
    if (!missing.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli merge: shards missing: %1").arg(missing.join(QStringLiteral(", "))));
        ++failures;
    }
    if (failures == parser.positionalArguments().size()) {
        discardIfEmptyAndNew(store, existed);
        return kInputsFailed;
    }
    // Sequences and suggestions may cross shard boundaries: found once over the whole project.
    if (!store.setSequences(SequenceBuilder::build(store.signatures()))) {
        printErr(QStringLiteral("markerlabel-cli merge: cannot write %1: %2").arg(store.filePath(), store.lastError()));
        return kInputsFailed;
    }
    const SuggestionSummary suggested = NeighbourSuggester::run(&store, &error);
    if (!error.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli merge: %1").arg(error));
        return kInputsFailed;
    }
    printSummary(store);
    printOut(QStringLiteral("suggestions:   %1 from neighbouring frames").arg(suggested.suggestions));
    return failures == 0 ? kOk : kInputsFailed;
}

int runReport(const QStringList &args)
{
    const QString cmd = QStringLiteral("report");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."), QStringLiteral("FILE"));
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("JSON file to write."), QStringLiteral("FILE"));
    parser.addOption(project);
    parser.addOption(out);
    if (int code = parse(parser, cmd, QStringLiteral("Write the JSON report of a project."), args); code >= 0)
        return code;
    if (!parser.isSet(project) || !parser.isSet(out))
        return usageError(cmd, QStringLiteral("--project FILE and --out FILE are required"));
    ProjectStore store;
    QString error;
    if (!openForReading(store, parser.value(project), &error)
        || !OutputGuard::checkFile(parser.value(out), protectedFilesOf(store), &error)
        || !ReportWriter::write(ReportWriter::build(store), parser.value(out), &error)) {
        printErr(QStringLiteral("markerlabel-cli report: %1").arg(error));
        return kInputsFailed;
    }
    return kOk;
}

int runSummary(const QStringList &args)
{
    const QString cmd = QStringLiteral("summary");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."), QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code = parse(parser, cmd, QStringLiteral("Print what a project holds."), args); code >= 0)
        return code;
    if (!parser.isSet(project))
        return usageError(cmd, QStringLiteral("--project FILE is required"));
    ProjectStore store;
    QString error;
    if (!openForReading(store, parser.value(project), &error)) {
        printErr(QStringLiteral("markerlabel-cli summary: %1").arg(error));
        return kInputsFailed;
    }
    printSummary(store);
    return kOk;
}

int runExport(const QStringList &args)
{
    const QString cmd = QStringLiteral("export");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."), QStringLiteral("FILE"));
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("Dataset folder to write."), QStringLiteral("DIR"));
    const QCommandLineOption format(QStringLiteral("format"), QStringLiteral("detect (default), obb or pose."),
                                    QStringLiteral("FORMAT"), QStringLiteral("detect"));
    const QCommandLineOption split(QStringLiteral("split"), QStringLiteral("Train,val,test ratios (default 0.7,0.15,0.15)."),
                                   QStringLiteral("R,R,R"));
    const QCommandLineOption perClass(QStringLiteral("per-class"),
                                      QStringLiteral("Labels per class and split, e.g. 130,25,200 (or 'paper')."),
                                      QStringLiteral("N,N,N"));
    const QCommandLineOption seed(QStringLiteral("seed"), QStringLiteral("Split and augmentation seed (default 0)."),
                                  QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption include(QStringLiteral("include"),
                                     QStringLiteral("accepted (default): accepted and manual labels; reviewed: only frames a "
                                                    "person reviewed; all: also unreviewed automatic labels."),
                                     QStringLiteral("WHAT"), QStringLiteral("accepted"));
    const QCommandLineOption includeFlagged(QStringLiteral("include-flagged"),
                                            QStringLiteral("Also export frames still flagged needs_review."));
    const QCommandLineOption augment(QStringLiteral("augment"), QStringLiteral("Augmented variants per training image."),
                                     QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption blurSynthesis(QStringLiteral("blur-synthesis"),
                                           QStringLiteral("Motion-blurred or defocused variants per sharp training image."),
                                           QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption link(QStringLiteral("link"), QStringLiteral("copy (default), hardlink or symlink."),
                                  QStringLiteral("HOW"), QStringLiteral("copy"));
    const QCommandLineOption negatives(QStringLiteral("negatives"),
                                       QStringLiteral("Largest share of background images (default 0.1)."),
                                       QStringLiteral("RATIO"), QStringLiteral("0.1"));
    const QCommandLineOption ranges(QStringLiteral("augment-ranges"),
                                    QStringLiteral("Augmentation ranges, e.g. brightness=1,contrast=0.5,hue=0.028,"
                                                   "saturation=0.1,scale=0.5,location=1,motion=35,defocus=8 (the defaults)."),
                                    QStringLiteral("K=V,..."));
    const QCommandLineOption resplit(QStringLiteral("resplit"),
                                     QStringLiteral("Split anew, ignoring the splits of earlier exports."));
    const QCommandLineOption force(QStringLiteral("force"),
                                   QStringLiteral("Write into a non-empty folder that is not an earlier export."));
    for (const auto &o : {project, out, format, split, perClass, seed, include, includeFlagged, augment, blurSynthesis,
                          ranges, link, negatives, resplit, force})
        parser.addOption(o);
    if (int code = parse(parser, cmd, QStringLiteral("Write an Ultralytics YOLO dataset from a project."), args); code >= 0)
        return code;
    if (!parser.isSet(project) || !parser.isSet(out))
        return usageError(cmd, QStringLiteral("--project FILE and --out DIR are required"));
    ExportOptions options;
    options.outDir = parser.value(out);
    const std::optional<YoloFormat> fmt = yoloFormatFromString(parser.value(format));
    if (!fmt)
        return usageError(cmd, QStringLiteral("--format takes detect, obb or pose"));
    options.format = *fmt;
    if (parser.isSet(split) && parser.isSet(perClass))
        return usageError(cmd, QStringLiteral("--split and --per-class exclude each other"));
    auto numbers = [](const QString &text, int count, bool integers, bool *ok) {
        QList<double> values;
        const QStringList parts = text.split(u',');
        *ok = parts.size() == count;
        for (const QString &p : parts) {
            bool good = false;
            const double v = integers ? double(p.trimmed().toInt(&good)) : p.trimmed().toDouble(&good);
            *ok = *ok && good && v >= 0;
            values << v;
        }
        return values;
    };
    bool ok = false;
    if (parser.isSet(split)) {
        const QList<double> r = numbers(parser.value(split), 3, false, &ok);
        if (!ok || r[0] + r[1] + r[2] <= 0 || r[1] <= 0)
            return usageError(cmd, QStringLiteral("--split takes three non-negative ratios with val > 0, e.g. 0.7,0.15,0.15"));
        const double sum = r[0] + r[1] + r[2];
        options.split.ratios = {r[0] / sum, r[1] / sum, r[2] / sum};
    }
    if (parser.isSet(perClass)) {
        if (parser.value(perClass) == QLatin1String("paper")) {
            options.split.perClass = SplitOptions::paperCounts();
        } else {
            const QList<double> c = numbers(parser.value(perClass), 3, true, &ok);
            if (!ok || c[1] <= 0)
                return usageError(cmd, QStringLiteral("--per-class takes three counts with val > 0, e.g. 130,25,200"));
            options.split.perClass = std::array<int, kSplitCount>{int(c[0]), int(c[1]), int(c[2])};
        }
    }
    options.split.seed = parser.value(seed).toULongLong(&ok);
    if (!ok)
        return usageError(cmd, QStringLiteral("--seed takes a non-negative integer"));
    const QString includeText = parser.value(include);
    if (includeText == QLatin1String("accepted"))
        options.include = IncludeMode::Accepted;
    else if (includeText == QLatin1String("reviewed"))
        options.include = IncludeMode::Reviewed;
    else if (includeText == QLatin1String("all"))
        options.include = IncludeMode::All;
    else
        return usageError(cmd, QStringLiteral("--include takes accepted, reviewed or all"));
    options.includeFlagged = parser.isSet(includeFlagged);
    options.augment = parser.value(augment).toInt(&ok);
    if (!ok || options.augment < 0)
        return usageError(cmd, QStringLiteral("--augment takes a non-negative integer"));
    options.blurSynthesis = parser.value(blurSynthesis).toInt(&ok);
    if (!ok || options.blurSynthesis < 0)
        return usageError(cmd, QStringLiteral("--blur-synthesis takes a non-negative integer"));
    if (parser.isSet(ranges)) {
        AugmentOptions &a = options.augmentOptions;
        const QHash<QString, double *> keys{{"brightness", &a.brightness}, {"contrast", &a.contrast}, {"hue", &a.hue},
                                            {"saturation", &a.saturation}, {"scale", &a.scale},
                                            {"motion", &a.maxMotionBlur}, {"defocus", &a.maxDefocus}};
        for (const QString &entry : parser.value(ranges).split(u',', Qt::SkipEmptyParts)) {
            const QString key = entry.section(u'=', 0, 0).trimmed();
            const double v = entry.section(u'=', 1).toDouble(&ok);
            if (!ok || v < 0 || (!keys.contains(key) && key != QLatin1String("location")))
                return usageError(cmd, QStringLiteral("--augment-ranges: cannot read '%1' (keys: brightness, contrast, hue, "
                                                      "saturation, scale, location, motion, defocus)").arg(entry));
            if (key == QLatin1String("location"))
                a.randomLocation = v != 0;
            else
                *keys.value(key) = v;
        }
    }
    const QString linkText = parser.value(link);
    if (linkText == QLatin1String("copy"))
        options.link = LinkMode::Copy;
    else if (linkText == QLatin1String("hardlink"))
        options.link = LinkMode::Hardlink;
    else if (linkText == QLatin1String("symlink"))
        options.link = LinkMode::Symlink;
    else
        return usageError(cmd, QStringLiteral("--link takes copy, hardlink or symlink"));
    options.negatives = parser.value(negatives).toDouble(&ok);
    if (!ok || options.negatives < 0 || options.negatives > 1)
        return usageError(cmd, QStringLiteral("--negatives takes a ratio from 0 to 1"));
    options.resplit = parser.isSet(resplit);
    options.force = parser.isSet(force);

    ProjectStore store;
    QString error;
    if (!store.open(parser.value(project), ProjectStore::OpenMode::OpenExisting, &error)) {
        printErr(QStringLiteral("markerlabel-cli export: %1").arg(error));
        return kInputsFailed;
    }
    ExportPlan plan;
    ExportSummary summary;
    ProgressPrinter progress(QStringLiteral("export"));
    const bool written = DatasetExporter::exportProject(&store, options, &plan, &summary, &error, [&](int done, int total) {
        progress.update(done, total);
        return !interrupted.load();
    });
    progress.finish();
    printOut(DatasetExporter::summaryText(plan, &summary));
    for (Split s : {Split::Train, Split::Val, Split::Test})
        if (!plan.items.isEmpty() && plan.split.images[int(s)] == 0)
            printErr(QStringLiteral("markerlabel-cli export: warning: no image in the %1 split (training needs train and "
                                    "val; `sweep` evaluates on test)")
                         .arg(keyword(s)));
    if (!written) {
        printErr(QStringLiteral("markerlabel-cli export: %1").arg(error));
        for (const QString &p : summary.problems.mid(1))
            printErr(QStringLiteral("  %1").arg(p));
        return kInputsFailed;
    }
    for (const QString &skipped : summary.skipped)
        printErr(skipped);
    printOut(QStringLiteral("dataset: %1").arg(QDir(options.outDir).absoluteFilePath(QStringLiteral("data.yaml"))));
    return summary.skipped.isEmpty() ? kOk : kInputsFailed;
}

int runImportYolo(const QStringList &args)
{
    const QString cmd = QStringLiteral("import-yolo");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("DIR"), QStringLiteral("YOLO dataset folder (data.yaml or classes.txt)."));
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file (created if missing)."),
                                     QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code = parse(parser, cmd, QStringLiteral("Read a YOLO dataset into a project as accepted labels."), args); code >= 0)
        return code;
    if (parser.positionalArguments().size() != 1 || !parser.isSet(project))
        return usageError(cmd, QStringLiteral("give one DIR and --project FILE"));
    ProjectStore store;
    QString error;
    const bool existed = QFileInfo::exists(parser.value(project));
    if (!store.open(parser.value(project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli import-yolo: %1").arg(error));
        return kInputsFailed;
    }
    YoloImportSummary summary;
    if (!YoloImporter::import(&store, parser.positionalArguments().first(), &summary, &error, [] { return !interrupted.load(); })) {
        printErr(QStringLiteral("markerlabel-cli import-yolo: %1").arg(error));
        discardIfEmptyAndNew(store, existed);
        return kInputsFailed;
    }
    discardIfEmptyAndNew(store, existed);
    for (const QString &p : summary.problems)
        printErr(p);
    for (const QString &note : summary.notes)
        printErr(note);
    printOut(QStringLiteral("imported %1 frames (%2 labels, %3 backgrounds); %4 were already in the project; %5 skipped")
                 .arg(summary.frames)
                 .arg(summary.labels)
                 .arg(summary.backgrounds)
                 .arg(summary.alreadyInProject)
                 .arg(summary.problems.size()));
    return summary.problems.isEmpty() ? kOk : kInputsFailed;
}

int runSweep(const QStringList &args)
{
    const QString cmd = QStringLiteral("sweep");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."), QStringLiteral("FILE"));
    const QCommandLineOption model(QStringLiteral("model"), QStringLiteral("Ultralytics ONNX export (YOLOv8/YOLO11 detect)."),
                                   QStringLiteral("M.onnx"));
    const QCommandLineOption predictions(QStringLiteral("predictions"),
                                         QStringLiteral("Folder of 'yolo predict save_txt=True save_conf=True' files."),
                                         QStringLiteral("DIR"));
    const QCommandLineOption frames(QStringLiteral("frames"),
                                    QStringLiteral("test (default: reviewed frames of the test split) or reviewed."),
                                    QStringLiteral("WHICH"), QStringLiteral("test"));
    const QCommandLineOption exportDir(QStringLiteral("export"), QStringLiteral("The test split of this export."),
                                       QStringLiteral("DIR"));
    const QCommandLineOption thresholds(QStringLiteral("thresholds"), QStringLiteral("FROM:TO:STEP (default 0.3:0.8:0.1)."),
                                        QStringLiteral("RANGE"), QStringLiteral("0.3:0.8:0.1"));
    const QCommandLineOption ceiling(QStringLiteral("max-misidentification"),
                                     QStringLiteral("Recommend the threshold with the best recognition under this rate."),
                                     QStringLiteral("RATE"));
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("Folder for sweep.csv, sweep.json and the plots."),
                                 QStringLiteral("DIR"));
    for (const auto &o : {project, model, predictions, frames, exportDir, thresholds, ceiling, out})
        parser.addOption(o);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Recognition and misidentification rates against the confidence threshold, "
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
    } else if (parser.value(frames) == QLatin1String("reviewed")) {
        request.frames = SweepFrames::Reviewed;
    } else if (parser.value(frames) != QLatin1String("test")) {
        return usageError(cmd, QStringLiteral("--frames takes test or reviewed"));
    }
    QString error;
    const std::optional<QList<double>> values = Sweep::parseThresholds(parser.value(thresholds), &error);
    if (!values)
        return usageError(cmd, error);
    request.options.thresholds = *values;
    if (parser.isSet(ceiling)) {
        bool ok = false;
        request.options.maxMisidentification = parser.value(ceiling).toDouble(&ok);
        if (!ok || *request.options.maxMisidentification < 0 || *request.options.maxMisidentification > 1)
            return usageError(cmd, QStringLiteral("--max-misidentification takes a rate from 0 to 1"));
    }
    ProjectStore store;
    if (!store.open(parser.value(project), ProjectStore::OpenMode::OpenExisting, &error)) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
        return kInputsFailed;
    }
    SweepResult result;
    QStringList problems;
    ProgressPrinter progress(QStringLiteral("sweep"));
    const bool ok = SweepRunner::run(&store, request, &result, &problems, &error, [&](const QString &, int done, int total) {
        progress.update(done, total);
        return !interrupted.load();
    });
    progress.finish();
    for (const QString &p : problems)
        printErr(p);
    if (!ok || interrupted.load()) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(ok ? QStringLiteral("interrupted") : error));
        return kInputsFailed;
    }
    for (const char *name : {"sweep.csv", "sweep.json", "recognition.png", "recognition.svg", "misidentification.png",
                             "misidentification.svg"})
        if (!OutputGuard::checkFile(QDir(parser.value(out)).filePath(QString::fromLatin1(name)), protectedFilesOf(store), &error)) {
            printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
            return kInputsFailed;
        }
    if (QFileInfo(parser.value(out)).exists() && !QFileInfo(parser.value(out)).isDir()) {
        printErr(QStringLiteral("markerlabel-cli sweep: --out %1 is a file, not a folder").arg(parser.value(out)));
        return kInputsFailed;
    }
    if (!Sweep::write(result, parser.value(out), &error) || !SweepPlot::writeAll(result, parser.value(out), &error)) {
        printErr(QStringLiteral("markerlabel-cli sweep: %1").arg(error));
        return kInputsFailed;
    }
    if (const QString warning = result.truthWarning(); !warning.isEmpty())
        printErr(QStringLiteral("markerlabel-cli sweep: warning: %1").arg(warning));
    std::fputs(qPrintable(Sweep::toCsv(result)), stdout);
    printOut(result.recommended ? QStringLiteral("recommended threshold: %1 (%2)").arg(*result.recommended, 0, 'f', 2).arg(result.recommendation)
                                : QStringLiteral("no threshold recommended: %1").arg(result.recommendation));
    printOut(QStringLiteral("wrote sweep.csv, sweep.json, recognition.png/.svg, misidentification.png/.svg to %1").arg(parser.value(out)));
    return problems.isEmpty() ? kOk : kInputsFailed;
}

struct Command {
    const char *name;
    const char *synopsis;
    const char *summary;
    int (*run)(const QStringList &args);
};

const Command commands[] = {
    {"annotate", "INPUT... --project FILE", "import frames and label the markers ArUco detection finds", runAnnotate},
    {"report", "--project FILE --out FILE", "write the project's JSON report", runReport},
    {"summary", "--project FILE", "print what a project holds", runSummary},
    {"merge", "PART... --project FILE", "merge shard projects into one", runMerge},
    {"export", "--project FILE --out DIR", "write an Ultralytics YOLO dataset", runExport},
    {"import-yolo", "DIR --project FILE", "read a YOLO dataset as accepted labels", runImportYolo},
    {"sweep", "--project FILE (--model M.onnx | --predictions DIR) --out DIR",
     "recognition and misidentification vs confidence threshold, next to OpenCV", runSweep},
    {"demo", "DIR [--seed N] [--backgrounds FOLDER [--frames N]]", "render the synthetic demo set with ground truth", runDemo},
    {"man", "", "print the manual page (roff): man -l <(markerlabel-cli man)", nullptr},
};

const char *const description = "Auto-annotation and review of ArUco markers for YOLO training sets.";
const char *const exitCodes = "0 all good, 1 some inputs failed (each is named on stderr; the rest was done), 2 usage error.";

QString overview()
{
    QString text = QStringLiteral("Usage: markerlabel-cli COMMAND [OPTIONS]\n       markerlabel-cli --version\n\n%1\n\nCommands:\n")
                       .arg(QLatin1String(description));
    for (const Command &c : commands) {
        const QString head = QStringLiteral("%1 %2").arg(QLatin1String(c.name), QLatin1String(c.synopsis)).trimmed();
        text += head.size() <= 34 ? QStringLiteral("  %1 %2\n").arg(head, -34).arg(QLatin1String(c.summary))
                                  : QStringLiteral("  %1\n  %2 %3\n").arg(head, QString(34, u' '), QLatin1String(c.summary));
    }
    text += QStringLiteral("\nRun 'markerlabel-cli COMMAND --help' for a command's options.\nExit codes: %1")
                .arg(QLatin1String(exitCodes));
    return text;
}

// roff needs its backslash, a leading dot or quote and hyphens in option names escaped.
QString roffEscape(QString text)
{
    text.replace(u'\\', QLatin1String("\\e"));
    text.replace(u'-', QLatin1String("\\-"));
    if (text.startsWith(u'.') || text.startsWith(u'\''))
        text.prepend(QLatin1String("\\&"));
    return text;
}

// One command's --help text as man page paragraphs: options and arguments as tagged items.
QString roffOfHelp(const QString &help)
{
    QString out;
    QString item;
    const QStringList lines = help.split(u'\n');
    for (qsizetype i = 1; i < lines.size(); ++i) { // line 0, the usage line, is the subsection title
        const QString &line = lines[i];
        if (line.trimmed().isEmpty())
            continue;
        if (!line.startsWith(u' ')) { // "Options:", "Arguments:" or the description
            out += line.endsWith(u':') ? QStringLiteral(".PP\n\\fI%1\\fR\n").arg(roffEscape(line))
                                       : QStringLiteral(".PP\n%1\n").arg(roffEscape(line));
            continue;
        }
        const QString trimmed = line.trimmed();
        const qsizetype gap = trimmed.indexOf(QLatin1String("  "));
        if (line.startsWith(QLatin1String("  ")) && !line.startsWith(QLatin1String("   ")) && gap > 0) {
            out += QStringLiteral(".TP\n\\fB%1\\fR\n%2\n").arg(roffEscape(trimmed.left(gap)), roffEscape(trimmed.mid(gap).trimmed()));
        } else if (line.startsWith(QLatin1String("  ")) && !line.startsWith(QLatin1String("   "))) {
            out += QStringLiteral(".TP\n\\fB%1\\fR\n").arg(roffEscape(trimmed)); // a term too long for its column
        } else {
            out += roffEscape(trimmed) + u'\n'; // continuation of the item above
        }
    }
    return out;
}

QString manPage()
{
    QString page = QStringLiteral(".TH MARKERLABEL\\-CLI 1 \"\" \"markerlabel-cli %1\" \"User Commands\"\n"
                                  ".SH NAME\nmarkerlabel\\-cli \\- %2\n"
                                  ".SH SYNOPSIS\n.B markerlabel\\-cli\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n.br\n"
                                  ".B markerlabel\\-cli\n\\-\\-version | \\-\\-help\n"
                                  ".SH DESCRIPTION\n"
                                  "Runs every step of MarkerLabel without a display: import frames and videos into a project, "
                                  "label ArUco markers automatically, merge shards of parallel runs, export Ultralytics YOLO datasets, "
                                  "import them back, and evaluate a trained model against the confidence threshold. "
                                  "Projects are SQLite files shared with the \\fBmarkerlabel\\fR review application.\n"
                                  ".SH COMMANDS\n")
                       .arg(QStringLiteral(MARKERLABEL_VERSION), roffEscape(QStringLiteral("auto-annotation and review of ArUco markers for YOLO training sets")));
    for (const Command &c : commands) {
        if (!c.run)
            continue;
        QString help;
        helpCapture = &help;
        c.run({QLatin1String(c.name), QStringLiteral("--help")});
        helpCapture = nullptr;
        page += QStringLiteral(".SS %1\n.B markerlabel\\-cli %1\n%2\n")
                    .arg(roffEscape(QLatin1String(c.name)), roffEscape(QLatin1String(c.synopsis)));
        page += roffOfHelp(help);
    }
    page += QStringLiteral(
        ".SH PARALLEL RUNS\n"
        "A large collection is split into \\fIn\\fR shards that run at once, each with a project of its own, "
        "and merged afterwards:\n"
        ".PP\n.nf\n"
        "parallel markerlabel\\-cli annotate /data/frames \\-\\-project part{}.mlproj \\-\\-shard {}/8 ::: $(seq 8)\n"
        "markerlabel\\-cli merge \\-\\-project all.mlproj part*.mlproj\n"
        ".fi\n"
        ".SH EXIT STATUS\n%1\n"
        ".SH ENVIRONMENT\n"
        ".TP\n.B QT_QPA_PLATFORM\nQt platform plugin; \\fBoffscreen\\fR unless set, so no display is needed.\n"
        ".SH FILES\n"
        ".TP\n.I PROJECT.mlproj\nThe project (SQLite); a lock on the file itself (not on its name) keeps a second writing process out, "
        "\\fIPROJECT.mlproj.frames/\\fR holds frames extracted from videos.\n"
        ".SH SEE ALSO\n\\fBmarkerlabel\\fR(1), the user guide in /usr/share/doc/markerlabel.\n")
                .arg(roffEscape(QLatin1String(exitCodes)));
    return page;
}

int runMan(const QStringList &args)
{
    QCommandLineParser parser;
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("Write the page to FILE instead of standard output."),
                                 QStringLiteral("FILE"));
    parser.addOption(out);
    if (int code = parse(parser, QStringLiteral("man"), QStringLiteral("Print the manual page of markerlabel-cli (roff)."), args);
        code >= 0)
        return code;
    const QByteArray page = manPage().toUtf8();
    if (!parser.isSet(out)) {
        std::fwrite(page.constData(), 1, size_t(page.size()), stdout);
        return kOk;
    }
    QSaveFile file(parser.value(out));
    if (!file.open(QIODevice::WriteOnly) || file.write(page) != page.size() || !file.commit()) {
        printErr(QStringLiteral("markerlabel-cli man: cannot write %1: %2").arg(parser.value(out), file.errorString()));
        return kInputsFailed;
    }
    return kOk;
}
} // namespace

int CliApp::run(const QStringList &arguments)
{
    std::signal(SIGINT, [](int) { interrupted.store(true); });
    std::signal(SIGTERM, [](int) { interrupted.store(true); });
    const QStringList args = arguments.mid(1);
    if (args.isEmpty()) {
        printErr(overview());
        return kUsage;
    }
    const QString command = args.first();
    if (command == QLatin1String("help") && args.size() > 1) // help COMMAND = COMMAND --help
        return run({arguments.first(), args[1], QStringLiteral("--help")});
    if (command == QLatin1String("--help") || command == QLatin1String("-h") || command == QLatin1String("help")) {
        printOut(overview());
        return kOk;
    }
    if (command == QLatin1String("--version") || command == QLatin1String("-v")) {
        printOut(QStringLiteral("markerlabel-cli %1 (OpenCV %2, Qt %3)")
                     .arg(QStringLiteral(MARKERLABEL_VERSION), openCvVersion(), QString::fromLatin1(qVersion())));
        return kOk;
    }
    if (command == QLatin1String("man"))
        return runMan(args);
    for (const Command &c : commands)
        if (c.run && command == QLatin1String(c.name))
            return c.run(args);
    printErr(QStringLiteral("markerlabel-cli: unknown command '%1'\n\n%2").arg(command, overview()));
    return kUsage;
}

} // namespace markerlabel
