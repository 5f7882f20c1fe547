#include "export/datasetexporter.h"

#include "export/datasetvalidator.h"
#include "export/exportmanifest.h"
#include "files/outputfolder.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QImageReader>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QSet>

#include <algorithm>

#include <unistd.h>

namespace markerlabel {

quint64 DatasetExporter::seededKey(quint64 seed, qint64 id)
{
    quint64 x = seed ^ (quint64(id) * 0x9E3779B97F4A7C15ULL);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ULL;
    return x ^ (x >> 29);
}

DatasetExporter::DatasetExporter(const ProjectStore *store, ExportOptions options)
    : m_store(store)
    , m_options(std::move(options))
{}

QString DatasetExporter::safeStem(const QString &displayName)
{
    QString stem =
        QFileInfo(displayName).path() == QLatin1String(".")
            ? QFileInfo(displayName).completeBaseName()
            : QFileInfo(displayName).path() + u'/' + QFileInfo(displayName).completeBaseName();
    stem.replace(u'\\', u'/');
    QStringList parts;
    for (QString part : stem.split(u'/', Qt::SkipEmptyParts)) {
        while (part.startsWith(u'.')) // "..", "." and hidden names alike
            part.remove(0, 1);
        if (!part.isEmpty())
            parts << part;
    }
    QString safe;
    for (const QChar c : parts.join(QStringLiteral("__")))
        safe += (c.isLetterOrNumber() && c.unicode() < 128) || c == u'-' || c == u'_' || c == u'.'
                    ? c
                    : u'_';
    while (safe.startsWith(u'.'))
        safe.remove(0, 1);
    return safe.isEmpty() ? QStringLiteral("frame") : safe.left(180);
}

ExportPlan DatasetExporter::plan() const
{
    ExportPlan plan;
    plan.projectFile = m_store->filePath();
    plan.markers = m_store->markerSetOrDefault();
    const QHash<qint64, QList<Label>> allLabels = m_store->labelsByFrame();
    QList<ExportItem> labelled, backgrounds;
    const QList<Frame> frames = m_store->frames();
    const QList<Source> sources = m_store->sources();
    for (const Frame &frame : frames)
        plan.protectedPaths << m_store->absolutePath(frame.path);
    for (const Frame &frame : frames) {
        ExportItem item;
        item.frame = frame;
        item.source = m_store->absolutePath(frame.path);
        // A frame whose path lies outside what was imported (a damaged or forged project part)
        // would copy a file nobody chose into the dataset.
        QString why = m_store->isInsideSources(item.source, sources)
                          ? leftOutBecause(frame)
                          : QStringLiteral("image lies outside the folders, videos and bags the "
                                           "project was made from");
        if (why.isEmpty())
            why = takeLabels(allLabels.value(frame.id), plan.markers, &item);
        const bool reviewed = frame.reviewState == ReviewState::Reviewed ||
                              frame.reviewState == ReviewState::Negative;
        if (why.isEmpty() && item.labels.isEmpty() && !reviewed)
            // Without a person's word an empty frame may hold a marker nobody labelled; as a
            // background image it would teach the model that markers are background.
            why = QStringLiteral("no labels and not confirmed negative");
        if (!why.isEmpty()) {
            ++plan.leftOut[why];
            if (!m_store->isInsideSources(item.source, sources))
                plan.leftOutFiles << QStringLiteral("%1: %2").arg(item.source, why);
        } else if (!item.labels.isEmpty())
            labelled.append(item);
        else
            backgrounds.append(item); // a person confirmed there is no marker
    }
    limitBackgrounds(&backgrounds, labelled.size(), &plan);
    splitAndName(labelled + backgrounds, &plan);
    return plan;
}

// Why a frame cannot be exported whatever its labels, or empty.
QString DatasetExporter::leftOutBecause(const Frame &frame) const
{
    const bool reviewed =
        frame.reviewState == ReviewState::Reviewed || frame.reviewState == ReviewState::Negative;
    if (frame.reviewState == ReviewState::Excluded)
        return QStringLiteral("excluded by a person");
    if (frame.detectState == DetectState::Failed)
        return QStringLiteral("image could not be read");
    if (frame.detectState == DetectState::Pending && frame.reviewState == ReviewState::Unreviewed)
        return QStringLiteral("not annotated yet");
    // A person's labels kept for an image that is another now: never out before a person looked
    // again, --include-flagged or not.
    if (!reviewed && frame.flags.contains(QLatin1String(flag::ImageChanged)))
        return QStringLiteral("image changed since a person labelled it; review it again");
    if (m_options.include == IncludeMode::Reviewed && !reviewed)
        return QStringLiteral("not reviewed (--include reviewed)");
    if (!m_options.includeFlagged && !reviewed &&
        frame.flags.contains(QLatin1String(flag::NeedsReview)))
        return QStringLiteral("flagged needs_review and not reviewed");
    return {};
}

// The labels a frame exports, mapped to the project's classes; or why its labels keep it out.
// A negative frame exports none.
QString DatasetExporter::takeLabels(const QList<Label> &labels, const MarkerSet &markers,
                                    ExportItem *item) const
{
    const Frame &frame = item->frame;
    if (frame.reviewState == ReviewState::Negative)
        return {};
    const bool reviewed = frame.reviewState == ReviewState::Reviewed;
    for (const Label &l : labels) {
        if (l.status == LabelStatus::Rejected)
            continue;
        if (l.status == LabelStatus::Suggested)
            return QStringLiteral("unresolved suggestions");
        if (l.status == LabelStatus::Auto && m_options.include == IncludeMode::Accepted &&
            !reviewed)
            return QStringLiteral("unreviewed automatic labels (see --include all)");
        const std::optional<MarkerClass> cls = markers.classFor(l.markerId);
        if (!cls)
            return QStringLiteral("a label outside the class map");
        // The store refuses such labels; a project from before it did may still hold one.
        if (!fitsImage(l.corners, frame.width, frame.height))
            return QStringLiteral("a label that does not fit its image");
        Label mapped = l;
        mapped.classIndex = cls->classIndex;
        item->labels.append(mapped);
    }
    return {};
}

// Backgrounds up to the chosen share, picked reproducibly.
void DatasetExporter::limitBackgrounds(QList<ExportItem> *backgrounds, qsizetype labelled,
                                       ExportPlan *plan) const
{
    const double share = std::clamp(m_options.negatives, 0.0, 1.0);
    const qsizetype allowed =
        share >= 1.0 ? backgrounds->size()
                     : qsizetype(std::floor(share / (1.0 - share) * double(labelled) + 1e-9));
    std::sort(backgrounds->begin(), backgrounds->end(),
              [&](const ExportItem &a, const ExportItem &b) {
                  return seededKey(m_options.split.seed, a.frame.id) <
                         seededKey(m_options.split.seed, b.frame.id);
              });
    if (backgrounds->size() > allowed) {
        plan->leftOut[QStringLiteral("background images over the --negatives share")] +=
            int(backgrounds->size() - allowed);
        backgrounds->resize(allowed);
    }
}

// The chosen frames split (keeping the splits of earlier exports unless told to split anew) and
// given file names unique in their split.
void DatasetExporter::splitAndName(QList<ExportItem> chosen, ExportPlan *plan) const
{
    QList<SplitItem> splitItems;
    for (const ExportItem &item : chosen) {
        SplitItem s;
        s.frameId = item.frame.id;
        s.sequenceId = item.frame.sequenceId;
        for (const Label &l : item.labels)
            s.classes << l.classIndex;
        if (!m_options.resplit)
            s.fixed = splitFromString(item.frame.split);
        splitItems << s;
    }
    plan->split = DatasetSplitter::split(splitItems, m_options.split);
    if (!plan->split.leftOut.isEmpty())
        plan->leftOut[QStringLiteral("per-class counts already reached")] +=
            int(plan->split.leftOut.size());

    std::array<QSet<QString>, kSplitCount> used;
    std::sort(chosen.begin(), chosen.end(),
              [](const ExportItem &a, const ExportItem &b) { return a.frame.id < b.frame.id; });
    for (ExportItem &item : chosen) {
        const auto it = plan->split.assignment.constFind(item.frame.id);
        if (it == plan->split.assignment.cend())
            continue;
        item.split = *it;
        const QString stem = safeStem(item.frame.displayName);
        QString name = stem;
        for (int n = 2; used[int(item.split)].contains(name.toLower()); ++n)
            name = QStringLiteral("%1_%2").arg(stem).arg(n);
        used[int(item.split)].insert(name.toLower());
        item.name = name;
        plan->labels += int(item.labels.size());
        plan->items.append(item);
    }
}

bool DatasetExporter::exportProject(ProjectStore *store, const ExportOptions &options,
                                    ExportPlan *plan, ExportSummary *summary, QString *error,
                                    const Progress &progress)
{
    ExportPlan localPlan;
    ExportPlan &p = plan ? *plan : localPlan;
    ExportSummary localSummary;
    ExportSummary &s = summary ? *summary : localSummary;
    p = DatasetExporter(store, options).plan();
    const bool ok = write(options, p, &s, error, progress);
    // Remember the splits even when validation failed: the files are there.
    if (!s.newSplits.isEmpty() && !store->setSplits(s.newSplits)) {
        if (error)
            *error = QStringLiteral("dataset written, but the splits could not be stored in %1: %2")
                         .arg(store->filePath(), store->lastError());
        return false;
    }
    return ok;
}

QString DatasetExporter::summaryText(const ExportPlan &plan, const ExportSummary *summary)
{
    QStringList lines;
    // Frames left out as they were written (an image gone or changed) are not counted in.
    const qsizetype leftWhileWriting = summary ? summary->skipped.size() : 0;
    lines << QStringLiteral("included: %1 images (%2 labels, %3 backgrounds)%4")
                 .arg(plan.items.size() - leftWhileWriting)
                 .arg(plan.labels)
                 .arg(plan.split.backgrounds[0] + plan.split.backgrounds[1] +
                      plan.split.backgrounds[2])
                 .arg(leftWhileWriting > 0
                          ? QStringLiteral("; %1 more were planned but left out as they were "
                                           "written (below)")
                                .arg(leftWhileWriting)
                          : QString());
    for (auto it = plan.leftOut.cbegin(); it != plan.leftOut.cend(); ++it)
        lines << QStringLiteral("left out: %1 frames, %2").arg(it.value()).arg(it.key());
    for (const QString &file : plan.leftOutFiles)
        lines << QStringLiteral("left out: %1").arg(file);
    QString header = QStringLiteral("%1").arg(QStringLiteral("class"), -14);
    for (Split s : {Split::Train, Split::Val, Split::Test})
        header += QStringLiteral("%1").arg(keyword(s), 8);
    lines << header;
    for (const MarkerClass &c : plan.markers.classes()) {
        QString row = QStringLiteral("%1").arg(c.name, -14);
        int sum = 0;
        for (Split s : {Split::Train, Split::Val, Split::Test}) {
            const int n = plan.split.labelsPerClass[int(s)].value(c.classIndex);
            sum += n;
            row += QStringLiteral("%1").arg(n, 8);
        }
        if (sum > 0)
            lines << row;
    }
    QString images = QStringLiteral("%1").arg(QStringLiteral("images"), -14);
    QString backgrounds = QStringLiteral("%1").arg(QStringLiteral("backgrounds"), -14);
    for (Split s : {Split::Train, Split::Val, Split::Test}) {
        images += QStringLiteral("%1").arg(plan.split.images[int(s)], 8);
        backgrounds += QStringLiteral("%1").arg(plan.split.backgrounds[int(s)], 8);
    }
    lines << images << backgrounds;
    if (summary)
        lines << QStringLiteral(
                     "written: %1 files; %2 augmented and %3 blur-synthesised training images")
                     .arg(summary->filesWritten)
                     .arg(summary->augmented)
                     .arg(summary->blurred);
    if (summary) {
        for (const QString &skipped : summary->skipped)
            lines << QStringLiteral("skipped: %1").arg(skipped);
        for (const QString &renamed : summary->renamed)
            lines << QStringLiteral("renamed: %1").arg(renamed);
        for (const QString &foreign : summary->foreign)
            lines << QStringLiteral("not ours: %1 (a file this export did not write)").arg(foreign);
        for (const QString &kept : summary->kept)
            lines
                << QStringLiteral(
                       "kept: %1 (listed by the earlier export but changed since, so not removed)")
                       .arg(kept);
    }
    return lines.join(u'\n');
}

} // namespace markerlabel
