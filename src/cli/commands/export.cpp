#include "clicommon.h"
#include "progressprinter.h"

#include "jobs/exportjob.h"

#include <QDir>

namespace markerlabel::cli {

int runExport(const QStringList &args)
{
    const QString cmd = QStringLiteral("export");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."),
                                     QStringLiteral("FILE"));
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("Dataset folder to write."),
                                 QStringLiteral("DIR"));
    const QCommandLineOption format(QStringLiteral("format"),
                                    QStringLiteral("detect (default), obb or pose."),
                                    QStringLiteral("FORMAT"), QStringLiteral("detect"));
    const QCommandLineOption split(QStringLiteral("split"),
                                   QStringLiteral("Train,val,test ratios (default 0.7,0.15,0.15)."),
                                   QStringLiteral("R,R,R"));
    const QCommandLineOption perClass(
        QStringLiteral("per-class"),
        QStringLiteral("Labels per class and split, e.g. 130,25,200 (or 'paper')."),
        QStringLiteral("N,N,N"));
    const QCommandLineOption seed(QStringLiteral("seed"),
                                  QStringLiteral("Split and augmentation seed (default 0)."),
                                  QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption include(
        QStringLiteral("include"),
        QStringLiteral("accepted (default): accepted and manual labels; reviewed: only frames a "
                       "person reviewed; all: also unreviewed automatic labels."),
        QStringLiteral("WHAT"), QStringLiteral("accepted"));
    const QCommandLineOption includeFlagged(
        QStringLiteral("include-flagged"),
        QStringLiteral("Also export frames still flagged needs_review."));
    const QCommandLineOption augment(QStringLiteral("augment"),
                                     QStringLiteral("Augmented variants per training image."),
                                     QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption blurSynthesis(
        QStringLiteral("blur-synthesis"),
        QStringLiteral("Motion-blurred or defocused variants per sharp training image."),
        QStringLiteral("N"), QStringLiteral("0"));
    const QCommandLineOption link(QStringLiteral("link"),
                                  QStringLiteral("copy (default), hardlink or symlink."),
                                  QStringLiteral("HOW"), QStringLiteral("copy"));
    const QCommandLineOption negatives(
        QStringLiteral("negatives"),
        QStringLiteral("Largest share of background images (default 0.1)."),
        QStringLiteral("RATIO"), QStringLiteral("0.1"));
    const QCommandLineOption ranges(
        QStringLiteral("augment-ranges"),
        QStringLiteral("Augmentation ranges, e.g. brightness=1,contrast=0.5,hue=0.028,"
                       "saturation=0.1,scale=0.5,location=1,motion=35,defocus=8 (the defaults)."),
        QStringLiteral("K=V,..."));
    const QCommandLineOption resplit(
        QStringLiteral("resplit"),
        QStringLiteral("Split anew, ignoring the splits of earlier exports."));
    const QCommandLineOption force(
        QStringLiteral("force"),
        QStringLiteral("Write into a non-empty folder that is not an earlier export."));
    for (const auto &o : {project, out, format, split, perClass, seed, include, includeFlagged,
                          augment, blurSynthesis, ranges, link, negatives, resplit, force})
        parser.addOption(o);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Write an Ultralytics YOLO dataset from a project."), args);
        code >= 0)
        return code;
    if (!parser.isSet(project) || !parser.isSet(out))
        return usageError(cmd, QStringLiteral("--project FILE and --out DIR are required"));
    ExportOptions options;
    options.outDir = parser.value(out);
    const std::optional<YoloFormat> fmt = yoloFormatFromString(parser.value(format));
    if (!fmt)
        return usageError(cmd, QStringLiteral("--format takes %1").arg(keywordList<YoloFormat>()));
    options.format = *fmt;
    if (parser.isSet(split) && parser.isSet(perClass))
        return usageError(cmd, QStringLiteral("--split and --per-class exclude each other"));
    auto numbers = [](const QString &text, int count, bool integers, bool *ok) {
        QList<double> values;
        const QStringList parts = text.split(u',');
        *ok = parts.size() == count;
        for (const QString &p : parts) {
            bool good = false;
            const double v =
                integers ? double(p.trimmed().toInt(&good)) : p.trimmed().toDouble(&good);
            *ok = *ok && good && v >= 0;
            values << v;
        }
        return values;
    };
    bool ok = false;
    if (parser.isSet(split)) {
        const QList<double> r = numbers(parser.value(split), 3, false, &ok);
        if (!ok || r[0] + r[1] + r[2] <= 0 || r[1] <= 0)
            return usageError(
                cmd,
                QStringLiteral(
                    "--split takes three non-negative ratios with val > 0, e.g. 0.7,0.15,0.15"));
        const double sum = r[0] + r[1] + r[2];
        options.split.ratios = {r[0] / sum, r[1] / sum, r[2] / sum};
    }
    if (parser.isSet(perClass)) {
        if (parser.value(perClass) == QLatin1String("paper")) {
            options.split.perClass = SplitOptions::paperCounts();
        } else {
            const QList<double> c = numbers(parser.value(perClass), 3, true, &ok);
            if (!ok || c[1] <= 0)
                return usageError(
                    cmd,
                    QStringLiteral("--per-class takes three counts with val > 0, e.g. 130,25,200"));
            options.split.perClass = std::array<int, kSplitCount>{int(c[0]), int(c[1]), int(c[2])};
        }
    }
    options.split.seed = parser.value(seed).toULongLong(&ok);
    if (!ok)
        return usageError(cmd, QStringLiteral("--seed takes a non-negative integer"));
    if (const auto mode = fromKeyword<IncludeMode>(parser.value(include)))
        options.include = *mode;
    else
        return usageError(cmd,
                          QStringLiteral("--include takes %1").arg(keywordList<IncludeMode>()));
    options.includeFlagged = parser.isSet(includeFlagged);
    options.augment = parser.value(augment).toInt(&ok);
    if (!ok || options.augment < 0)
        return usageError(cmd, QStringLiteral("--augment takes a non-negative integer"));
    options.blurSynthesis = parser.value(blurSynthesis).toInt(&ok);
    if (!ok || options.blurSynthesis < 0)
        return usageError(cmd, QStringLiteral("--blur-synthesis takes a non-negative integer"));
    if (parser.isSet(ranges)) {
        AugmentOptions &a = options.augmentOptions;
        const QHash<QString, double *> keys{
            {"brightness", &a.brightness}, {"contrast", &a.contrast}, {"hue", &a.hue},
            {"saturation", &a.saturation}, {"scale", &a.scale},       {"motion", &a.maxMotionBlur},
            {"defocus", &a.maxDefocus}};
        for (const QString &entry : parser.value(ranges).split(u',', Qt::SkipEmptyParts)) {
            const QString key = entry.section(u'=', 0, 0).trimmed();
            const double v = entry.section(u'=', 1).toDouble(&ok);
            if (!ok || v < 0 || (!keys.contains(key) && key != QLatin1String("location")))
                return usageError(
                    cmd, QStringLiteral(
                             "--augment-ranges: cannot read '%1' (keys: brightness, contrast, hue, "
                             "saturation, scale, location, motion, defocus)")
                             .arg(entry));
            if (key == QLatin1String("location"))
                a.randomLocation = v != 0;
            else
                *keys.value(key) = v;
        }
    }
    if (const auto mode = fromKeyword<LinkMode>(parser.value(link)))
        options.link = *mode;
    else
        return usageError(cmd, QStringLiteral("--link takes %1").arg(keywordList<LinkMode>()));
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
    ExportJob job(&store, options);
    runJob(job, cmd);
    const ExportPlan &plan = job.outcome().plan;
    const ExportSummary &summary = job.outcome().summary;
    const bool written = !job.hasFailed();
    error = job.errorString();
    printOut(DatasetExporter::summaryText(plan, &summary));
    for (Split s : {Split::Train, Split::Val, Split::Test})
        if (!plan.items.isEmpty() && plan.split.images[int(s)] == 0)
            printErr(QStringLiteral("markerlabel-cli export: warning: no image in the %1 split "
                                    "(training needs train and "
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
    printOut(QStringLiteral("dataset: %1")
                 .arg(QDir(options.outDir).absoluteFilePath(QStringLiteral("data.yaml"))));
    return summary.skipped.isEmpty() ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
