#include "clicommon.h"
#include "commandline.h"
#include "progressprinter.h"

#include "jobs/exportjob.h"
#include "jobs/foxgloveexportjob.h"

#include <QDir>

#include <limits>

namespace markerlabel::cli {

namespace {
// The options, as --help lists them.
struct ExportFlags {
    QCommandLineOption project{QStringLiteral("project"), QStringLiteral("Project file."),
                               QStringLiteral("FILE")};
    QCommandLineOption out{QStringLiteral("out"), QStringLiteral("Dataset folder to write."),
                           QStringLiteral("DIR")};
    QCommandLineOption format{
        QStringLiteral("format"),
        QStringLiteral("detect (default), obb or pose: a YOLO dataset; foxglove: the labels back "
                       "into each ROS bag's recording, an MCAP file per bag with a "
                       "foxglove.ImageAnnotations message per labelled frame on <image "
                       "topic>/annotations, for Foxglove's Image panel."),
        QStringLiteral("FORMAT"), QStringLiteral("detect")};
    QCommandLineOption withImages{
        QStringLiteral("with-images"),
        QStringLiteral("foxglove: also write the frames (as foxglove.CompressedImage, the "
                       "recorded bytes), so the file stands alone.")};
    QCommandLineOption split{QStringLiteral("split"),
                             QStringLiteral("Train,val,test ratios (default 0.7,0.15,0.15)."),
                             QStringLiteral("R,R,R")};
    QCommandLineOption perClass{
        QStringLiteral("per-class"),
        QStringLiteral("Labels per class and split, e.g. 130,25,200 (or 'paper')."),
        QStringLiteral("N,N,N")};
    QCommandLineOption seed{QStringLiteral("seed"),
                            QStringLiteral("Split and augmentation seed (default 0)."),
                            QStringLiteral("N"), QStringLiteral("0")};
    QCommandLineOption include{
        QStringLiteral("include"),
        QStringLiteral("accepted (default): accepted and manual labels; reviewed: only frames a "
                       "person reviewed; all: also unreviewed automatic labels."),
        QStringLiteral("WHAT"), QStringLiteral("accepted")};
    QCommandLineOption includeFlagged{
        QStringLiteral("include-flagged"),
        QStringLiteral("Also export frames still flagged needs_review.")};
    QCommandLineOption augment{QStringLiteral("augment"),
                               QStringLiteral("Augmented variants per training image."),
                               QStringLiteral("N"), QStringLiteral("0")};
    QCommandLineOption blurSynthesis{
        QStringLiteral("blur-synthesis"),
        QStringLiteral("Motion-blurred or defocused variants per sharp training image."),
        QStringLiteral("N"), QStringLiteral("0")};
    QCommandLineOption link{QStringLiteral("link"),
                            QStringLiteral("copy (default), hardlink or symlink."),
                            QStringLiteral("HOW"), QStringLiteral("copy")};
    QCommandLineOption negatives{
        QStringLiteral("negatives"),
        QStringLiteral("Largest share of background images (default 0.1)."),
        QStringLiteral("RATIO"), QStringLiteral("0.1")};
    QCommandLineOption ranges{
        QStringLiteral("augment-ranges"),
        QStringLiteral("Augmentation ranges, e.g. brightness=1,contrast=0.5,hue=0.028,"
                       "saturation=0.1,scale=0.5,location=1,motion=35,defocus=8 (the defaults)."),
        QStringLiteral("K=V,...")};
    QCommandLineOption resplit{
        QStringLiteral("resplit"),
        QStringLiteral("Split anew, ignoring the splits of earlier exports.")};
    QCommandLineOption force{
        QStringLiteral("force"),
        QStringLiteral("Write into a non-empty folder that is not an earlier export.")};

    QList<QCommandLineOption> all() const
    {
        return {project, out,       format,         withImages, split,         perClass,
                seed,    include,   includeFlagged, augment,    blurSynthesis, ranges,
                link,    negatives, resplit,        force};
    }
};

// Three comma-separated non-negative numbers.
QList<double> numbers(const QString &text, int count, bool integers, bool *ok)
{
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
}

// --split or --per-class; the problems are kept in `line`.
SplitOptions readSplit(CommandLine &line, const ExportFlags &f)
{
    SplitOptions split;
    bool ok = false;
    if (line.isSet(f.split) && line.isSet(f.perClass))
        line.fail(QStringLiteral("--split and --per-class exclude each other"));
    if (line.isSet(f.split)) {
        const QList<double> r = numbers(line.value(f.split), 3, false, &ok);
        if (ok && r[0] + r[1] + r[2] > 0 && r[1] > 0) {
            const double sum = r[0] + r[1] + r[2];
            split.ratios = {r[0] / sum, r[1] / sum, r[2] / sum};
        } else {
            line.fail(QStringLiteral(
                "--split takes three non-negative ratios with val > 0, e.g. 0.7,0.15,0.15"));
        }
    }
    if (line.value(f.perClass) == QLatin1String("paper")) {
        split.perClass = SplitOptions::paperCounts();
    } else if (line.isSet(f.perClass)) {
        const QList<double> c = numbers(line.value(f.perClass), 3, true, &ok);
        if (ok && c[1] > 0)
            split.perClass = std::array<int, kSplitCount>{int(c[0]), int(c[1]), int(c[2])};
        else
            line.fail(
                QStringLiteral("--per-class takes three counts with val > 0, e.g. 130,25,200"));
    }
    split.seed = line.value(f.seed).toULongLong(&ok);
    if (!ok)
        line.fail(QStringLiteral("--seed takes a whole number of at least 0"));
    return split;
}

// --augment-ranges K=V,...; false with the usage problem.
bool readAugmentRanges(const QString &text, AugmentOptions *a, QString *problem)
{
    const QHash<QString, double *> keys{
        {"brightness", &a->brightness}, {"contrast", &a->contrast}, {"hue", &a->hue},
        {"saturation", &a->saturation}, {"scale", &a->scale},       {"motion", &a->maxMotionBlur},
        {"defocus", &a->maxDefocus}};
    for (const QString &entry : text.split(u',', Qt::SkipEmptyParts)) {
        bool ok = false;
        const QString key = entry.section(u'=', 0, 0).trimmed();
        const double v = entry.section(u'=', 1).toDouble(&ok);
        if (!ok || v < 0 || (!keys.contains(key) && key != QLatin1String("location"))) {
            *problem =
                QStringLiteral("--augment-ranges: cannot read '%1' (keys: brightness, "
                               "contrast, hue, saturation, scale, location, motion, defocus)")
                    .arg(entry);
            return false;
        }
        if (key == QLatin1String("location"))
            a->randomLocation = v != 0;
        else
            *keys.value(key) = v;
    }
    return true;
}

// The export's options from the command line; the problems are kept in `line`.
ExportOptions readOptions(CommandLine &line, const ExportFlags &f)
{
    ExportOptions options;
    options.outDir = line.value(f.out);
    options.format = line.keyword<YoloFormat>(f.format, QStringLiteral("foxglove"));
    options.include = line.keyword<IncludeMode>(f.include);
    options.link = line.keyword<LinkMode>(f.link);
    constexpr int kAny = std::numeric_limits<int>::max();
    options.augment = line.integer(f.augment, 0, kAny);
    options.blurSynthesis = line.integer(f.blurSynthesis, 0, kAny);
    options.negatives = line.number(f.negatives, 0, 1, true);
    options.split = readSplit(line, f);
    if (QString problem;
        line.isSet(f.ranges) &&
        !readAugmentRanges(line.value(f.ranges), &options.augmentOptions, &problem))
        line.fail(problem);
    options.includeFlagged = line.isSet(f.includeFlagged);
    options.resplit = line.isSet(f.resplit);
    options.force = line.isSet(f.force);
    return options;
}

// Runs the export job and says what it wrote, what it left out and why.
int writeDataset(ProjectStore &store, const ExportOptions &options)
{
    const QString cmd = QStringLiteral("export");
    ExportJob job(&store, options);
    runJob(job, cmd);
    const ExportPlan &plan = job.outcome().plan;
    const ExportSummary &summary = job.outcome().summary;
    printOut(DatasetExporter::summaryText(plan, &summary));
    for (Split s : {Split::Train, Split::Val, Split::Test})
        if (!plan.items.isEmpty() && plan.split.images[int(s)] == 0)
            printErr(QStringLiteral("markerlabel-cli export: warning: no image in the %1 split "
                                    "(training needs train and "
                                    "val; `sweep` evaluates on test)")
                         .arg(keyword(s)));
    if (job.hasFailed()) {
        for (const QString &skipped : summary.skipped) // named on stderr whatever failed after
            printErr(skipped);
        printErr(QStringLiteral("markerlabel-cli export: %1").arg(job.errorString()));
        for (const QString &p : summary.problems.mid(1))
            printErr(QStringLiteral("  %1").arg(p));
        return kInputsFailed;
    }
    for (const QString &skipped : summary.skipped)
        printErr(skipped);
    for (const QString &file : plan.leftOutFiles)
        printErr(QStringLiteral("left out: %1").arg(file));
    printOut(QStringLiteral("dataset: %1")
                 .arg(QDir(options.outDir).absoluteFilePath(QStringLiteral("data.yaml"))));
    // A frame left out for its own file (changed, gone, outside the sources) is a failed input.
    return summary.skipped.isEmpty() && plan.leftOutFiles.isEmpty() ? kOk : kInputsFailed;
}
// The Foxglove export: says what it wrote and what it left out.
int writeFoxglove(ProjectStore &store, const FoxgloveOptions &options)
{
    const QString cmd = QStringLiteral("export");
    FoxgloveExportJob job(&store, options);
    runJob(job, cmd);
    const FoxgloveSummary &s = job.summary();
    for (const QString &problem : s.problems)
        printErr(problem);
    if (job.hasFailed()) {
        printErr(QStringLiteral("markerlabel-cli export: %1").arg(job.errorString()));
        return kInputsFailed;
    }
    printOut(
        QStringLiteral("wrote %1 files for %2 bags: %3 annotation messages (%4 labels)%5")
            .arg(s.files.size())
            .arg(s.bags)
            .arg(s.messages)
            .arg(s.labels)
            .arg(options.withImages ? QStringLiteral(", %1 images").arg(s.images) : QString()));
    for (const QString &file : s.files)
        printOut(file);
    if (job.isCancelled())
        return kInputsFailed;
    return s.problems.isEmpty() ? kOk : kInputsFailed;
}
} // namespace

int runExport(const QStringList &args)
{
    const ExportFlags flags;
    CommandLine line(QStringLiteral("export"), flags.all());
    if (int code =
            line.parse(QStringLiteral("Write an Ultralytics YOLO dataset from a project."), args);
        code >= 0)
        return code;
    line.require({flags.project, flags.out});
    const bool foxglove = line.value(flags.format) == u"foxglove";
    if (!foxglove && line.isSet(flags.withImages))
        line.fail(QStringLiteral("--with-images goes with --format foxglove"));
    const ExportOptions options = foxglove ? ExportOptions{} : readOptions(line, flags);
    if (line.hasProblem())
        return line.usageError();
    ProjectStore store;
    if (!line.openProject(flags.project, store))
        return kInputsFailed;
    if (foxglove)
        return writeFoxglove(store, {line.value(flags.out), line.isSet(flags.withImages)});
    return writeDataset(store, options);
}

} // namespace markerlabel::cli
