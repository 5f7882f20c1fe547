#include "export/datasetexporter.h"

#include "export/datasetvalidator.h"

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

namespace {
quint64 mix(quint64 seed, qint64 id)
{
    quint64 x = seed ^ (quint64(id) * 0x9E3779B97F4A7C15ULL);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ULL;
    return x ^ (x >> 29);
}

bool writeText(const QString &path, const QByteArray &bytes, QString *error)
{
    QSaveFile file(path); // whole or not at all, synced: for the files that describe the dataset
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size() || !file.commit()) {
        *error = QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
        return false;
    }
    return true;
}

// Label files and images are many and small; syncing each would double the export time. The
// manifest, written before them and again after, is what makes an interrupted export cleanable.
bool writePlain(const QString &path, const QByteArray &bytes, QString *error)
{
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate) || file.write(bytes) != bytes.size()) {
        *error = QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
        return false;
    }
    return true;
}

// Resolves `relative` under `root` and refuses anything that would land outside it.
std::optional<QString> inside(const QDir &root, const QString &relative)
{
    const QString rootPath = QDir::cleanPath(root.absolutePath());
    const QString path = QDir::cleanPath(root.absoluteFilePath(relative));
    if (!path.startsWith(rootPath + u'/'))
        return std::nullopt;
    return path;
}
} // namespace

DatasetExporter::DatasetExporter(const ProjectStore *store, ExportOptions options)
    : m_store(store)
    , m_options(std::move(options))
{
}

QString DatasetExporter::safeStem(const QString &displayName)
{
    QString stem = QFileInfo(displayName).path() == QLatin1String(".")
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
        safe += (c.isLetterOrNumber() && c.unicode() < 128) || c == u'-' || c == u'_' || c == u'.' ? c : u'_';
    while (safe.startsWith(u'.'))
        safe.remove(0, 1);
    return safe.isEmpty() ? QStringLiteral("frame") : safe.left(180);
}

ExportPlan DatasetExporter::plan() const
{
    ExportPlan plan;
    plan.projectFile = m_store->filePath();
    plan.markers = m_store->markerSet().value_or(*MarkerSet::preset(QStringLiteral("rcll")));
    const QHash<qint64, QList<Label>> allLabels = m_store->labelsByFrame();
    QList<ExportItem> labelled, backgrounds;
    for (const Frame &frame : m_store->frames()) {
        auto leave = [&](const QString &reason) { ++plan.leftOut[reason]; };
        if (frame.reviewState == ReviewState::Excluded) {
            leave(QStringLiteral("excluded by a person"));
            continue;
        }
        if (frame.detectState == DetectState::Failed) {
            leave(QStringLiteral("image could not be read"));
            continue;
        }
        if (frame.detectState == DetectState::Pending && frame.reviewState == ReviewState::Unreviewed) {
            leave(QStringLiteral("not annotated yet"));
            continue;
        }
        const bool reviewed = frame.reviewState == ReviewState::Reviewed || frame.reviewState == ReviewState::Negative;
        if (m_options.include == IncludeMode::Reviewed && !reviewed) {
            leave(QStringLiteral("not reviewed (--include reviewed)"));
            continue;
        }
        if (!m_options.includeFlagged && !reviewed && frame.flags.contains(QLatin1String(flag::NeedsReview))) {
            leave(QStringLiteral("flagged needs_review and not reviewed"));
            continue;
        }
        ExportItem item;
        item.frame = frame;
        item.source = m_store->absolutePath(frame.path);
        if (frame.reviewState != ReviewState::Negative) {
            bool blocked = false;
            for (const Label &l : allLabels.value(frame.id)) {
                if (l.status == LabelStatus::Rejected)
                    continue;
                if (l.status == LabelStatus::Suggested) {
                    leave(QStringLiteral("unresolved suggestions"));
                    blocked = true;
                    break;
                }
                if (l.status == LabelStatus::Auto && m_options.include == IncludeMode::Accepted && !reviewed) {
                    leave(QStringLiteral("unreviewed automatic labels (see --include all)"));
                    blocked = true;
                    break;
                }
                const std::optional<MarkerClass> cls = plan.markers.classFor(l.markerId);
                if (!cls) {
                    leave(QStringLiteral("a label outside the class map"));
                    blocked = true;
                    break;
                }
                Label mapped = l;
                mapped.classIndex = cls->classIndex;
                item.labels.append(mapped);
            }
            if (blocked)
                continue;
        }
        if (!item.labels.isEmpty()) {
            labelled.append(item);
        } else if (reviewed) {
            backgrounds.append(item); // a person confirmed there is no marker
        } else {
            // Without a person's word an empty frame may hold a marker nobody labelled; as a
            // background image it would teach the model that markers are background.
            leave(QStringLiteral("no labels and not confirmed negative"));
        }
    }

    // Backgrounds up to the chosen share, picked reproducibly.
    const double share = std::clamp(m_options.negatives, 0.0, 1.0);
    const qsizetype allowed = share >= 1.0 ? backgrounds.size()
                                           : qsizetype(std::floor(share / (1.0 - share) * double(labelled.size()) + 1e-9));
    std::sort(backgrounds.begin(), backgrounds.end(), [&](const ExportItem &a, const ExportItem &b) {
        return mix(m_options.split.seed, a.frame.id) < mix(m_options.split.seed, b.frame.id);
    });
    if (backgrounds.size() > allowed) {
        plan.leftOut[QStringLiteral("background images over the --negatives share")] += int(backgrounds.size() - allowed);
        backgrounds.resize(allowed);
    }

    QList<ExportItem> chosen = labelled + backgrounds;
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
    plan.split = DatasetSplitter::split(splitItems, m_options.split);
    if (!plan.split.leftOut.isEmpty())
        plan.leftOut[QStringLiteral("per-class counts already reached")] += int(plan.split.leftOut.size());

    std::array<QSet<QString>, kSplitCount> used;
    std::sort(chosen.begin(), chosen.end(), [](const ExportItem &a, const ExportItem &b) { return a.frame.id < b.frame.id; });
    for (ExportItem &item : chosen) {
        const auto it = plan.split.assignment.constFind(item.frame.id);
        if (it == plan.split.assignment.cend())
            continue;
        item.split = *it;
        const QString stem = safeStem(item.frame.displayName);
        QString name = stem;
        for (int n = 2; used[int(item.split)].contains(name.toLower()); ++n)
            name = QStringLiteral("%1_%2").arg(stem).arg(n);
        used[int(item.split)].insert(name.toLower());
        item.name = name;
        plan.labels += int(item.labels.size());
        plan.items.append(item);
    }
    return plan;
}

namespace {
// QSaveFile's temporary name for `name` (name.XXXXXX), left behind only by a kill mid-write where
// the file system has no O_TMPFILE.
bool isSaveFileLeftover(const QString &entry)
{
    for (const char *name : {DatasetExporter::kManifest, "data.yaml", "classes.txt"}) {
        const QString base = QString::fromLatin1(name) + u'.';
        if (entry.size() == base.size() + 6 && entry.startsWith(base))
            return true;
    }
    return false;
}

// Makes `options.outDir` ready for the files in `planned`. From the first write on, the folder is
// covered by a manifest: the new one lists the old export's files too until they are removed, so
// a kill at any moment leaves a folder the next export recognises as its own and can clean.
bool prepareOutput(const ExportOptions &options, const QStringList &planned, QString *error)
{
    QDir out(options.outDir);
    if (QFileInfo(options.outDir).exists() && !QFileInfo(options.outDir).isDir()) {
        *error = QStringLiteral("%1 exists and is not a folder").arg(options.outDir);
        return false;
    }
    if (!QDir().mkpath(options.outDir)) {
        *error = QStringLiteral("cannot create %1").arg(options.outDir);
        return false;
    }
    const QString manifestPath = out.filePath(QString::fromLatin1(DatasetExporter::kManifest));
    const QStringList entries = out.entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden | QDir::System);
    QStringList previous;
    if (QFile::exists(manifestPath)) {
        QFile file(manifestPath);
        if (!file.open(QIODevice::ReadOnly)) {
            *error = QStringLiteral("cannot read %1").arg(manifestPath);
            return false;
        }
        for (const QJsonValue &v : QJsonDocument::fromJson(file.readAll()).object().value(QLatin1String("files")).toArray())
            previous << v.toString();
    } else {
        const bool onlyLeftovers = std::all_of(entries.cbegin(), entries.cend(), isSaveFileLeftover);
        if (!onlyLeftovers && !options.force) {
            *error = QStringLiteral("%1 is not empty and holds no earlier MarkerLabel export; choose another folder or use --force")
                         .arg(options.outDir);
            return false;
        }
    }
    QStringList covered = previous;
    const QSet<QString> known(previous.cbegin(), previous.cend()); // tens of thousands of names
    for (const QString &file : planned)
        if (!known.contains(file))
            covered << file;
    const QJsonObject manifest{{"tool", "MarkerLabel"}, {"complete", false}, {"files", QJsonArray::fromStringList(covered)}};
    if (!writeText(manifestPath, QJsonDocument(manifest).toJson(), error))
        return false;
    // The previous export's files (exactly those), our own temporaries, then folders left empty.
    for (const QString &relative : previous)
        if (const std::optional<QString> path = inside(out, relative); path && QFileInfo(*path).isFile())
            QFile::remove(*path);
    for (const QString &entry : entries)
        if (isSaveFileLeftover(entry))
            QFile::remove(out.filePath(entry));
    for (const char *sub : {"images/train", "images/val", "images/test", "labels/train", "labels/val", "labels/test",
                            "images", "labels"})
        out.rmdir(QString::fromLatin1(sub)); // only succeeds when empty
    // Ultralytics keys its label cache on file sizes and paths: a stale one would hide our labels.
    for (const QFileInfo &cache : QDir(out.filePath(QStringLiteral("labels"))).entryInfoList({QStringLiteral("*.cache")}, QDir::Files))
        QFile::remove(cache.absoluteFilePath());
    return true;
}

// Every file an export of `plan` may write, relative to its folder.
QStringList plannedFiles(const ExportOptions &options, const ExportPlan &plan)
{
    QStringList planned{QStringLiteral("data.yaml"), QStringLiteral("classes.txt")};
    for (const ExportItem &item : plan.items) {
        planned << QStringLiteral("images/%1/%2.%3").arg(keyword(item.split), item.name, QFileInfo(item.source).suffix().toLower())
                << QStringLiteral("labels/%1/%2.txt").arg(keyword(item.split), item.name);
        if (item.split == Split::Train && !item.labels.isEmpty()) {
            for (int k = 1; k <= options.augment; ++k)
                planned << QStringLiteral("images/train/%1_aug%2.jpg").arg(item.name).arg(k)
                        << QStringLiteral("labels/train/%1_aug%2.txt").arg(item.name).arg(k);
            for (int k = 1; k <= options.blurSynthesis; ++k)
                planned << QStringLiteral("images/train/%1_blur%2.jpg").arg(item.name).arg(k)
                        << QStringLiteral("labels/train/%1_blur%2.txt").arg(item.name).arg(k);
        }
    }
    return planned;
}
} // namespace

bool DatasetExporter::exportProject(ProjectStore *store, const ExportOptions &options, ExportPlan *plan,
                                    ExportSummary *summary, QString *error, const Progress &progress)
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

namespace {
// Why `path` cannot go into a dataset any more, or empty: gone, empty, or not an image.
QString unusableImage(const QString &path)
{
    const QFileInfo info(path);
    if (!info.exists())
        return QStringLiteral("image file is gone (moved or deleted since it was annotated)");
    if (info.size() == 0)
        return QStringLiteral("image file is empty");
    QImageReader reader(path);
    if (!reader.canRead() || !reader.size().isValid())
        return QStringLiteral("no longer an image Qt can read (%1)").arg(reader.errorString());
    return {};
}
} // namespace

bool DatasetExporter::write(const ExportOptions &options, const ExportPlan &plan, ExportSummary *summary,
                            QString *error, const Progress &progress)
{
    ExportSummary local;
    ExportSummary &s = summary ? *summary : local;
    s = ExportSummary();
    QString message;
    auto failed = [&](const QString &text) {
        if (error)
            *error = text;
        s.problems << text;
        return false;
    };
    if (plan.items.isEmpty())
        return failed(QStringLiteral("nothing to export: no frame qualifies (%1)").arg(summaryText(plan)));
    if (!prepareOutput(options, plannedFiles(options, plan), &message))
        return failed(message);
    const QDir out(QFileInfo(options.outDir).absoluteFilePath());
    QStringList written;
    QJsonArray manifestFrames;
    for (Split split : {Split::Train, Split::Val, Split::Test}) {
        if (plan.split.images[int(split)] == 0)
            continue;
        QDir().mkpath(out.filePath(QStringLiteral("images/") + keyword(split)));
        QDir().mkpath(out.filePath(QStringLiteral("labels/") + keyword(split)));
    }
    const Augmenter augmenter(options.augmentOptions);
    QList<const ExportItem *> trainLabelled;
    for (const ExportItem &item : plan.items)
        if (item.split == Split::Train && !item.labels.isEmpty())
            trainLabelled << &item;
    const int total = int(plan.items.size() + trainLabelled.size() * (options.augment + options.blurSynthesis));
    int done = 0;
    auto tick = [&] {
        ++done;
        if (progress && !progress(done, total)) {
            s.cancelled = true;
            return false;
        }
        return true;
    };
    auto writeLabels = [&](const QString &relative, const QList<QString> &lines) {
        QStringList unique;
        for (const QString &line : lines)
            if (!unique.contains(line))
                unique << line;
        const QByteArray bytes = unique.isEmpty() ? QByteArray() : (unique.join(u'\n') + u'\n').toUtf8();
        const std::optional<QString> path = inside(out, relative);
        if (!path)
            return failed(QStringLiteral("refusing to write outside %1: %2").arg(out.path(), relative));
        if (!writePlain(*path, bytes, &message))
            return failed(message);
        written << relative;
        return true;
    };

    QHash<qint64, QString> &newSplits = s.newSplits;
    QSet<qint64> skippedFrames;
    for (const ExportItem &item : plan.items) {
        const QString &source = item.source;
        // Only the header is read: a full decode would cost more than the copy.
        if (const QString why = unusableImage(source); !why.isEmpty()) {
            s.skipped << QStringLiteral("%1: %2; left out").arg(source, why);
            skippedFrames.insert(item.frame.id);
            if (!tick())
                break;
            continue;
        }
        const QString suffix = QFileInfo(source).suffix().toLower();
        const QString imageRel = QStringLiteral("images/%1/%2.%3").arg(keyword(item.split), item.name, suffix);
        const std::optional<QString> target = inside(out, imageRel);
        if (!target)
            return failed(QStringLiteral("refusing to write outside %1: %2").arg(out.path(), imageRel));
        QFile::remove(*target);
        bool ok = false;
        switch (options.link) {
        case LinkMode::Copy:
            ok = QFile::copy(source, *target);
            break;
        case LinkMode::Hardlink:
            ok = ::link(QFile::encodeName(source).constData(), QFile::encodeName(*target).constData()) == 0;
            break;
        case LinkMode::Symlink:
            ok = QFile::link(QFileInfo(source).canonicalFilePath(), *target);
            break;
        }
        if (!ok)
            return failed(QStringLiteral("cannot write %1 from %2").arg(*target, source));
        written << imageRel;
        QStringList lines;
        for (const Label &l : item.labels)
            lines << YoloFormatIo::formatLine(options.format, l.classIndex, l.corners, QSize(item.frame.width, item.frame.height));
        if (!writeLabels(QStringLiteral("labels/%1/%2.txt").arg(keyword(item.split), item.name), lines))
            return false;
        ++s.images;
        s.labels += int(item.labels.size());
        s.backgrounds += item.labels.isEmpty() ? 1 : 0;
        manifestFrames.append(QJsonObject{{"image", imageRel}, {"frame", item.frame.displayName}, {"split", keyword(item.split)}});
        if (item.frame.split != keyword(item.split))
            newSplits.insert(item.frame.id, keyword(item.split));
        if (!tick())
            break;
    }

    trainLabelled.removeIf([&](const ExportItem *item) { return skippedFrames.contains(item->frame.id); });

    // Augmented and blur-synthesised variants of labelled training images.
    auto toAugment = [](const QList<Label> &labels) {
        QList<AugmentLabel> result;
        for (const Label &l : labels)
            result.append({l.classIndex, l.corners});
        return result;
    };
    auto writeVariant = [&](const ExportItem &item, const AugmentedImage &image, const QString &tag) {
        const QString stem = QStringLiteral("%1_%2").arg(item.name, tag);
        const QString imageRel = QStringLiteral("images/train/%1.jpg").arg(stem);
        const std::optional<QString> path = inside(out, imageRel);
        if (!path || !writePlain(*path, image.jpeg, &message))
            return failed(path ? message : QStringLiteral("refusing to write outside %1").arg(out.path()));
        written << imageRel;
        QStringList lines;
        for (const AugmentLabel &l : image.labels)
            lines << YoloFormatIo::formatLine(options.format, l.classIndex, l.corners, image.size);
        if (!writeLabels(QStringLiteral("labels/train/%1.txt").arg(stem), lines))
            return false;
        manifestFrames.append(QJsonObject{{"image", imageRel}, {"frame", item.frame.displayName}, {"split", "train"},
                                          {"augmentation", image.description}});
        return true;
    };
    for (qsizetype i = 0; i < trainLabelled.size() && !s.cancelled; ++i) {
        const ExportItem &item = *trainLabelled[i];
        const QString &source = item.source;
        for (int k = 0; k < options.augment && !s.cancelled; ++k) {
            const quint64 key = mix(options.split.seed + quint64(k) * 7919, item.frame.id);
            const ExportItem *other = trainLabelled.size() > 1 ? trainLabelled[qsizetype((i + 1 + key % quint64(trainLabelled.size() - 1)) % trainLabelled.size())] : nullptr;
            const std::optional<AugmentedImage> image = augmenter.augment(
                source, toAugment(item.labels), other ? other->source : QString(),
                other ? toAugment(other->labels) : QList<AugmentLabel>(), key, &message);
            if (!image) { // this image could not be augmented; the others still are
                s.skipped << QStringLiteral("%1: no augmented variant: %2").arg(source, message);
                tick();
                continue;
            }
            if (!writeVariant(item, *image, QStringLiteral("aug%1").arg(k + 1)))
                return false;
            ++s.augmented;
            tick();
        }
        for (int k = 0; k < options.blurSynthesis && !s.cancelled; ++k) {
            if (item.frame.sharpness < options.sharpFrame) {
                tick();
                continue; // already blurred: blurring more would not give a known-good hard example
            }
            const std::optional<AugmentedImage> image = augmenter.blurSynthesis(
                source, toAugment(item.labels), mix(options.split.seed + 104729 + quint64(k), item.frame.id), &message);
            if (!image) {
                s.skipped << QStringLiteral("%1: no blur-synthesised variant: %2").arg(source, message);
                tick();
                continue;
            }
            if (!writeVariant(item, *image, QStringLiteral("blur%1").arg(k + 1)))
                return false;
            ++s.blurred;
            tick();
        }
    }

    // data.yaml (with the training command), classes.txt, manifest.
    YoloFormatIo::DataYaml yaml;
    yaml.path = out.absolutePath();
    for (Split split : {Split::Train, Split::Val, Split::Test})
        if (plan.split.images[int(split)] > 0)
            yaml.splits.insert(keyword(split), {QStringLiteral("images/") + keyword(split)});
    for (const MarkerClass &c : plan.markers.classes())
        yaml.names.insert(c.classIndex, c.name);
    if (options.format == YoloFormat::Pose)
        yaml.kptShape = QStringLiteral("[4, 3]");
    const QString task = options.format == YoloFormat::Detect ? QStringLiteral("detect")
                         : options.format == YoloFormat::Obb  ? QStringLiteral("obb")
                                                                : QStringLiteral("pose");
    const QStringList header{
        QStringLiteral("Written by MarkerLabel %1 from %2.").arg(QStringLiteral(MARKERLABEL_VERSION), plan.projectFile),
        QStringLiteral("Train with left-right flips off (a mirrored ArUco marker is another marker):"),
        QStringLiteral("  yolo %1 train data=%2 fliplr=0").arg(task, out.absoluteFilePath(QStringLiteral("data.yaml"))),
    };
    if (!writeText(out.filePath(QStringLiteral("data.yaml")), YoloFormatIo::writeDataYaml(yaml, header).toUtf8(), &message))
        return failed(message);
    written << QStringLiteral("data.yaml");
    QStringList classNames;
    for (const MarkerClass &c : plan.markers.classes())
        classNames << c.name;
    if (!writeText(out.filePath(QStringLiteral("classes.txt")), (classNames.join(u'\n') + u'\n').toUtf8(), &message))
        return failed(message);
    written << QStringLiteral("classes.txt");
    s.filesWritten = int(written.size());
    const QJsonObject manifest{{"tool", "MarkerLabel"},
                               {"complete", !s.cancelled},
                               {"version", MARKERLABEL_VERSION},
                               {"project", plan.projectFile},
                               {"format", keyword(options.format)},
                               {"written_at", QDateTime::currentDateTimeUtc().toString(Qt::ISODate)},
                               {"files", QJsonArray::fromStringList(written)},
                               {"images", manifestFrames}};
    if (!writeText(out.filePath(QString::fromLatin1(kManifest)), QJsonDocument(manifest).toJson(), &message))
        return failed(message);
    if (s.cancelled)
        return failed(QStringLiteral("export cancelled; the folder holds a partial dataset listed in its manifest"));

    s.problems = DatasetValidator::validate(out.absolutePath(), options.format);
    if (!s.problems.isEmpty()) {
        if (error)
            *error = QStringLiteral("the written dataset fails validation: %1").arg(s.problems.first());
        return false;
    }
    return true;
}

QString DatasetExporter::summaryText(const ExportPlan &plan, const ExportSummary *summary)
{
    QStringList lines;
    lines << QStringLiteral("included: %1 images (%2 labels, %3 backgrounds)")
                 .arg(plan.items.size())
                 .arg(plan.labels)
                 .arg(plan.split.backgrounds[0] + plan.split.backgrounds[1] + plan.split.backgrounds[2]);
    for (auto it = plan.leftOut.cbegin(); it != plan.leftOut.cend(); ++it)
        lines << QStringLiteral("left out: %1 frames, %2").arg(it.value()).arg(it.key());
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
        lines << QStringLiteral("written: %1 files; %2 augmented and %3 blur-synthesised training images")
                     .arg(summary->filesWritten)
                     .arg(summary->augmented)
                     .arg(summary->blurred);
    if (summary)
        for (const QString &skipped : summary->skipped)
            lines << QStringLiteral("skipped: %1").arg(skipped);
    return lines.join(u'\n');
}

} // namespace markerlabel
