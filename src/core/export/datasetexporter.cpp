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

namespace {
quint64 mix(quint64 seed, qint64 id)
{
    quint64 x = seed ^ (quint64(id) * 0x9E3779B97F4A7C15ULL);
    x ^= x >> 31;
    x *= 0xBF58476D1CE4E5B9ULL;
    return x ^ (x >> 29);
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
    plan.markers = m_store->markerSetOrDefault();
    const QHash<qint64, QList<Label>> allLabels = m_store->labelsByFrame();
    QList<ExportItem> labelled, backgrounds;
    const QList<Frame> frames = m_store->frames();
    for (const Frame &frame : frames)
        plan.protectedPaths << m_store->absolutePath(frame.path);
    for (const Frame &frame : frames) {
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
// A temporary of our three fixed files (name.XXXXXX, QSaveFile's and OutputFolder's pattern), left
// behind only by a kill mid-write.
bool isSaveFileLeftover(const QString &entry)
{
    for (const char *name : {DatasetExporter::kManifest, "data.yaml", "classes.txt"}) {
        const QString base = QString::fromLatin1(name) + u'.';
        if (entry.size() == base.size() + 6 && entry.startsWith(base))
            return true;
    }
    return false;
}

const char *const kSplitFolders[] = {"images/train", "images/val", "images/test", "labels/train", "labels/val", "labels/test"};

// The files one exported image brings: the image, its labels, and its variants.
QStringList filesOf(const ExportOptions &options, const ExportItem &item, const QString &name)
{
    const QString split = keyword(item.split);
    QStringList files{QStringLiteral("images/%1/%2.%3").arg(split, name, QFileInfo(item.source).suffix().toLower()),
                      QStringLiteral("labels/%1/%2.txt").arg(split, name)};
    if (item.split == Split::Train && !item.labels.isEmpty()) {
        for (int k = 1; k <= options.augment; ++k)
            files << QStringLiteral("images/train/%1_aug%2.jpg").arg(name).arg(k)
                  << QStringLiteral("labels/train/%1_aug%2.txt").arg(name).arg(k);
        for (int k = 1; k <= options.blurSynthesis; ++k)
            files << QStringLiteral("images/train/%1_blur%2.jpg").arg(name).arg(k)
                  << QStringLiteral("labels/train/%1_blur%2.txt").arg(name).arg(k);
    }
    return files;
}

// What is in the folder before an export writes: the earlier export's files that are still its
// own (and may go), those it must keep, and whether anything else is there.
struct FolderState {
    std::optional<ExportManifest> previous;
    QList<ManifestFile> removable;
    QSet<QString> removableNames;
    QStringList kept;      // listed by the earlier export but changed since: not ours any more
    QStringList leftovers; // our temporaries from a killed export
};

bool inspectFolder(const OutputFolder &folder, const ExportOptions &options, FolderState *state, QString *error)
{
    const QString manifestName = QString::fromLatin1(DatasetExporter::kManifest);
    const QStringList entries = folder.entries();
    const EntryStat manifestStat = folder.stat(manifestName);
    if (manifestStat.exists) {
        QString why;
        const std::optional<QByteArray> bytes = folder.readFile(manifestName, ExportManifest::kMaxBytes, &why);
        if (bytes)
            state->previous = ExportManifest::fromJson(*bytes, &why);
        if (!state->previous) {
            *error = QStringLiteral("%1 is not a MarkerLabel export manifest (%2); an export never overwrites it. Choose another folder")
                         .arg(folder.filePath(manifestName), why);
            return false;
        }
        for (const ManifestFile &f : state->previous->files) {
            const EntryStat now = folder.stat(f.path);
            if (!now.exists)
                continue;
            if (state->previous->stillOurs(f, now)) {
                // Listed from now on as it is now, whoever's clock it was planned by.
                state->removable << ManifestFile{f.path, true, false, now.size, now.mtimeNs};
                state->removableNames.insert(f.path);
            } else if (!now.directory) {
                state->kept << f.path;
            }
        }
        for (const QString &entry : entries)
            if (isSaveFileLeftover(entry) && folder.stat(entry).regular
                && state->previous->stillOurs(ManifestFile{entry, false, true, 0, 0}, folder.stat(entry)))
                state->leftovers << entry;
    } else {
        const bool onlyLeftovers = std::all_of(entries.cbegin(), entries.cend(), isSaveFileLeftover);
        if (!onlyLeftovers && !options.force) {
            *error = QStringLiteral("%1 is not empty and holds no earlier MarkerLabel export; choose another folder or use --force")
                         .arg(folder.path());
            return false;
        }
        if (onlyLeftovers)
            state->leftovers = entries;
    }
    // The parents first, so a linked images/ is named rather than images/train behind it.
    QStringList folders{QStringLiteral("images"), QStringLiteral("labels")};
    for (const char *sub : kSplitFolders)
        folders << QString::fromLatin1(sub);
    for (const QString &sub : std::as_const(folders)) {
        const EntryStat st = folder.stat(sub);
        if (st.exists && !st.directory) {
            *error = QStringLiteral("%1 is %2; MarkerLabel never writes through links. Choose another folder")
                         .arg(folder.filePath(sub), st.symlink ? QStringLiteral("a symbolic link") : QStringLiteral("not a folder"));
            return false;
        }
    }
    for (const char *fixed : {"data.yaml", "classes.txt"}) {
        const QString name = QString::fromLatin1(fixed);
        if (folder.stat(name).exists && !state->removableNames.contains(name)) {
            *error = QStringLiteral("%1 was not written by MarkerLabel (or was changed since); an export never overwrites "
                                    "a file it did not write, even with --force. Choose another folder")
                         .arg(folder.filePath(name));
            return false;
        }
    }
    return true;
}

// The project's own images (or the project) inside the folder: an export there could remove or
// overwrite what the project reads. Returns one such path, or empty.
QString protectedInside(const OutputFolder &folder, const ExportPlan &plan, int *count)
{
    const QString root = folder.canonicalPath() + u'/';
    QString first;
    *count = 0;
    QStringList candidates = plan.protectedPaths;
    candidates << plan.projectFile;
    for (const QString &path : std::as_const(candidates)) {
        const QString canonical = QFileInfo(path).canonicalFilePath();
        const QString spelled = QDir::cleanPath(QFileInfo(path).absoluteFilePath());
        if ((!canonical.isEmpty() && canonical.startsWith(root)) || spelled.startsWith(folder.path() + u'/')) {
            if (first.isEmpty())
                first = path;
            ++*count;
        }
    }
    return first;
}

// Final file stems: the planned ones, or the next free "name_N" where a file the export did not
// write (or no longer owns) has the name. Nothing is ever written over such a file.
QList<QString> chooseNames(const OutputFolder &folder, const ExportOptions &options, const ExportPlan &plan,
                           const FolderState &state, QStringList *renamed)
{
    auto occupied = [&](const QString &relative) {
        return !state.removableNames.contains(relative) && folder.stat(relative).exists;
    };
    std::array<QSet<QString>, kSplitCount> used;
    for (const ExportItem &item : plan.items)
        used[int(item.split)].insert(item.name.toLower());
    QList<QString> names;
    for (const ExportItem &item : plan.items) {
        QString name = item.name;
        auto clashes = [&](const QString &candidate) {
            const QStringList files = filesOf(options, item, candidate);
            return std::any_of(files.cbegin(), files.cend(), occupied);
        };
        if (clashes(name)) {
            QString candidate;
            for (int n = 2;; ++n) {
                candidate = QStringLiteral("%1_%2").arg(item.name).arg(n);
                if (!used[int(item.split)].contains(candidate.toLower()) && !clashes(candidate))
                    break;
            }
            used[int(item.split)].insert(candidate.toLower());
            *renamed << QStringLiteral("%1 -> %2 (a file that is not this export's has the name)").arg(item.name, candidate);
            name = candidate;
        }
        names << name;
    }
    return names;
}

// Lists the earlier export's files and the planned ones in a manifest first, so at every moment
// every file the export may have made is listed; then removes the earlier export's files (exactly
// those still its own), our temporaries and folders left empty.
bool prepareOutput(OutputFolder &folder, const ExportOptions &options, const ExportPlan &plan, const FolderState &state,
                   const QStringList &planned, qint64 startedNs, QString *error)
{
    ExportManifest manifest;
    manifest.startedNs = startedNs;
    manifest.project = plan.projectFile;
    manifest.format = keyword(options.format);
    manifest.files = state.removable;
    const QSet<QString> plannedNames(planned.cbegin(), planned.cend());
    for (ManifestFile &f : manifest.files)
        f.planned = plannedNames.contains(f.path); // the old file, or the new one made after startedNs
    for (const QString &file : planned)
        if (!state.removableNames.contains(file))
            manifest.files.append(ManifestFile{file, false, true, 0, 0});
    if (!folder.replaceFile(QString::fromLatin1(DatasetExporter::kManifest), manifest.toJson(), error))
        return false;
    for (const ManifestFile &f : state.removable)
        if (f.path != QLatin1String(DatasetExporter::kManifest) && !folder.removeFile(f.path, error))
            return false;
    for (const QString &entry : state.leftovers)
        folder.removeFile(entry, error);
    for (const char *sub : kSplitFolders)
        folder.removeEmptyFolder(QString::fromLatin1(sub));
    folder.removeEmptyFolder(QStringLiteral("images"));
    folder.removeEmptyFolder(QStringLiteral("labels"));
    // Ultralytics keys its label cache on file sizes and paths: a stale one would hide our labels.
    // Only in a folder of ours: the cache was made from our dataset.
    if (state.previous)
        for (const QString &entry : folder.entries(QStringLiteral("labels")))
            if (entry.endsWith(QLatin1String(".cache")) && folder.stat(QStringLiteral("labels/") + entry).regular)
                folder.removeFile(QStringLiteral("labels/") + entry, error);
    return true;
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
    if (!info.isFile()) // a FIFO or a device would block or never end
        return QStringLiteral("not a regular file");
    if (info.size() == 0)
        return QStringLiteral("image file is empty");
    QImageReader reader(path);
    if (!reader.canRead() || !reader.size().isValid())
        return QStringLiteral("no longer an image Qt can read (%1)").arg(reader.errorString());
    return {};
}
} // namespace

namespace {
// Writes one export's files into an OutputFolder and records each file's identity for the manifest.
class ExportWriter
{
public:
    ExportWriter(OutputFolder &folder, const ExportOptions &options)
        : m_folder(folder)
        , m_options(options)
    {
    }
    QString message;
    QList<ManifestFile> written;
    QList<ManifestImage> images;

    bool record(const QString &relative)
    {
        const EntryStat st = m_folder.stat(relative);
        written.append(ManifestFile{relative, true, false, st.size, st.mtimeNs});
        return true;
    }
    bool image(const QString &source, const QString &relative)
    {
        bool ok = false;
        switch (m_options.link) {
        case LinkMode::Copy:
            ok = m_folder.copyFile(source, relative, &message);
            break;
        case LinkMode::Hardlink:
            ok = m_folder.hardlinkFile(source, relative, &message);
            break;
        case LinkMode::Symlink:
            ok = m_folder.symlinkFile(QFileInfo(source).canonicalFilePath(), relative, &message);
            break;
        }
        return ok && record(relative);
    }
    // Identical lines are written once; returns the number of lines written, or -1.
    int labels(const QString &relative, const QStringList &lines)
    {
        QStringList unique;
        QSet<QString> seen;
        for (const QString &line : lines)
            if (!seen.contains(line)) {
                seen.insert(line);
                unique << line;
            }
        const QByteArray bytes = unique.isEmpty() ? QByteArray() : (unique.join(u'\n') + u'\n').toUtf8();
        if (!m_folder.createFile(relative, bytes, &message))
            return -1;
        record(relative);
        return int(unique.size());
    }
    bool bytes(const QString &relative, const QByteArray &data)
    {
        return m_folder.createFile(relative, data, &message) && record(relative);
    }
    bool fixedFile(const QString &relative, const QByteArray &data)
    {
        return m_folder.replaceFile(relative, data, &message) && record(relative);
    }

private:
    OutputFolder &m_folder;
    const ExportOptions &m_options;
};

QList<AugmentLabel> toAugment(const QList<Label> &labels)
{
    QList<AugmentLabel> result;
    for (const Label &l : labels)
        result.append({l.classIndex, l.corners});
    return result;
}

QByteArray dataYamlOf(const ExportOptions &options, const ExportPlan &plan, const OutputFolder &folder)
{
    YoloFormatIo::DataYaml yaml;
    // No `path:`: Ultralytics then reads the splits beside data.yaml, so the folder can be moved or
    // copied (a relative `path` would be taken relative to its datasets_dir, an absolute one would
    // keep pointing at the original).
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
        QStringLiteral("  yolo %1 train data=%2 fliplr=0").arg(task, folder.filePath(QStringLiteral("data.yaml"))),
    };
    return YoloFormatIo::writeDataYaml(yaml, header).toUtf8();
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
    const qint64 startedNs = QDateTime::currentMSecsSinceEpoch() * 1000000LL;
    OutputFolder folder; // locked until this function returns
    if (!folder.open(options.outDir, &message))
        return failed(message);
    int inside = 0;
    if (const QString first = protectedInside(folder, plan, &inside); !first.isEmpty())
        return failed(QStringLiteral("%1 holds files this project reads (%2%3); an export there could remove or overwrite "
                                     "them. Export into another folder")
                          .arg(folder.path(), first, inside > 1 ? QStringLiteral(" and %1 more").arg(inside - 1) : QString()));
    FolderState state;
    if (!inspectFolder(folder, options, &state, &message))
        return failed(message);
    const QList<QString> names = chooseNames(folder, options, plan, state, &s.renamed);
    QStringList planned{QStringLiteral("data.yaml"), QStringLiteral("classes.txt")};
    for (qsizetype i = 0; i < plan.items.size(); ++i)
        planned << filesOf(options, plan.items[i], names[i]);
    if (!prepareOutput(folder, options, plan, state, planned, startedNs, &message))
        return failed(message);
    s.kept = state.kept;

    ExportWriter writer(folder, options);
    const Augmenter augmenter(options.augmentOptions);
    QList<qsizetype> trainLabelled;
    for (qsizetype i = 0; i < plan.items.size(); ++i)
        if (plan.items[i].split == Split::Train && !plan.items[i].labels.isEmpty())
            trainLabelled << i;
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

    QSet<qint64> skippedFrames;
    for (qsizetype i = 0; i < plan.items.size(); ++i) {
        const ExportItem &item = plan.items[i];
        // Only the header is read: a full decode would cost more than the copy.
        if (const QString why = unusableImage(item.source); !why.isEmpty()) {
            s.skipped << QStringLiteral("%1: %2; left out").arg(item.source, why);
            skippedFrames.insert(item.frame.id);
            if (!tick())
                break;
            continue;
        }
        const QStringList files = filesOf(options, item, names[i]);
        if (!writer.image(item.source, files[0]))
            return failed(writer.message);
        QStringList lines;
        for (const Label &l : item.labels)
            lines << YoloFormatIo::formatLine(options.format, l.classIndex, l.corners, QSize(item.frame.width, item.frame.height));
        const int labelsWritten = writer.labels(files[1], lines);
        if (labelsWritten < 0)
            return failed(writer.message);
        ++s.images;
        s.labels += labelsWritten;
        s.backgrounds += item.labels.isEmpty() ? 1 : 0;
        writer.images.append({files[0], item.frame.displayName, keyword(item.split), {}});
        if (item.frame.split != keyword(item.split))
            s.newSplits.insert(item.frame.id, keyword(item.split));
        if (!tick())
            break;
    }
    trainLabelled.removeIf([&](qsizetype i) { return skippedFrames.contains(plan.items[i].frame.id); });

    // Augmented and blur-synthesised variants of labelled training images.
    auto writeVariant = [&](qsizetype i, const AugmentedImage &image, const QString &tag) {
        const QString stem = QStringLiteral("%1_%2").arg(names[i], tag);
        const QString imageRel = QStringLiteral("images/train/%1.jpg").arg(stem);
        if (!writer.bytes(imageRel, image.jpeg))
            return failed(writer.message);
        QStringList lines;
        for (const AugmentLabel &l : image.labels)
            lines << YoloFormatIo::formatLine(options.format, l.classIndex, l.corners, image.size);
        if (writer.labels(QStringLiteral("labels/train/%1.txt").arg(stem), lines) < 0)
            return failed(writer.message);
        writer.images.append({imageRel, plan.items[i].frame.displayName, QStringLiteral("train"), image.description});
        return true;
    };
    for (qsizetype t = 0; t < trainLabelled.size() && !s.cancelled; ++t) {
        const qsizetype i = trainLabelled[t];
        const ExportItem &item = plan.items[i];
        for (int k = 0; k < options.augment && !s.cancelled; ++k) {
            const quint64 key = mix(options.split.seed + quint64(k) * 7919, item.frame.id);
            const ExportItem *other = trainLabelled.size() > 1
                                          ? &plan.items[trainLabelled[qsizetype((t + 1 + key % quint64(trainLabelled.size() - 1)) % trainLabelled.size())]]
                                          : nullptr;
            const std::optional<AugmentedImage> image = augmenter.augment(
                item.source, toAugment(item.labels), other ? other->source : QString(),
                other ? toAugment(other->labels) : QList<AugmentLabel>(), key, &message);
            if (!image) { // this image could not be augmented; the others still are
                s.skipped << QStringLiteral("%1: no augmented variant: %2").arg(item.source, message);
                tick();
                continue;
            }
            if (!writeVariant(i, *image, QStringLiteral("aug%1").arg(k + 1)))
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
                item.source, toAugment(item.labels), mix(options.split.seed + 104729 + quint64(k), item.frame.id), &message);
            if (!image) {
                s.skipped << QStringLiteral("%1: no blur-synthesised variant: %2").arg(item.source, message);
                tick();
                continue;
            }
            if (!writeVariant(i, *image, QStringLiteral("blur%1").arg(k + 1)))
                return false;
            ++s.blurred;
            tick();
        }
    }

    // data.yaml (with the training command), classes.txt, manifest.
    if (!writer.fixedFile(QStringLiteral("data.yaml"), dataYamlOf(options, plan, folder)))
        return failed(writer.message);
    QStringList classNames;
    for (const MarkerClass &c : plan.markers.classes())
        classNames << c.name;
    if (!writer.fixedFile(QStringLiteral("classes.txt"), (classNames.join(u'\n') + u'\n').toUtf8()))
        return failed(writer.message);
    s.filesWritten = int(writer.written.size());
    ExportManifest manifest;
    manifest.complete = !s.cancelled;
    manifest.startedNs = startedNs;
    manifest.project = plan.projectFile;
    manifest.format = keyword(options.format);
    manifest.files = writer.written;
    manifest.images = writer.images;
    if (!folder.replaceFile(QString::fromLatin1(kManifest), manifest.toJson(), &message))
        return failed(message);
    if (s.cancelled)
        return failed(QStringLiteral("export cancelled; the folder holds a partial dataset listed in its manifest"));

    // Problems of files this export did not write (a --force export beside someone's files) are
    // theirs: said, but no failure of the export.
    QSet<QString> ours;
    for (const ManifestFile &f : writer.written)
        ours.insert(folder.filePath(f.path));
    for (const QString &problem : DatasetValidator::validate(folder.path(), options.format)) {
        QString file = problem.section(QStringLiteral(": "), 0, 0);
        file = file.section(QStringLiteral(" line "), 0, 0);
        if (ours.contains(file) || !file.startsWith(folder.path() + u'/'))
            s.problems << problem;
        else
            s.foreign << problem;
    }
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
    if (summary) {
        for (const QString &skipped : summary->skipped)
            lines << QStringLiteral("skipped: %1").arg(skipped);
        for (const QString &renamed : summary->renamed)
            lines << QStringLiteral("renamed: %1").arg(renamed);
        for (const QString &foreign : summary->foreign)
            lines << QStringLiteral("not ours: %1 (a file this export did not write)").arg(foreign);
        for (const QString &kept : summary->kept)
            lines << QStringLiteral("kept: %1 (listed by the earlier export but changed since, so not removed)").arg(kept);
    }
    return lines.join(u'\n');
}

} // namespace markerlabel
