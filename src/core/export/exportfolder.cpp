#include "export/exportfolder.h"

#include "export/exportmanifest.h"

#include <QDir>
#include <QFileInfo>

namespace markerlabel::exportfolder {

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

const char *const kSplitFolders[] = {"images/train", "images/val", "images/test",
                                     "labels/train", "labels/val", "labels/test"};
} // namespace

// The files one exported image brings: the image, its labels, and its variants.
QStringList filesOf(const ExportOptions &options, const ExportItem &item, const QString &name)
{
    const QString split = keyword(item.split);
    QStringList files{QStringLiteral("images/%1/%2.%3")
                          .arg(split, name, QFileInfo(item.source).suffix().toLower()),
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

bool inspectFolder(const OutputFolder &folder, const ExportOptions &options, FolderState *state,
                   QString *error)
{
    const QString manifestName = QString::fromLatin1(DatasetExporter::kManifest);
    const QStringList entries = folder.entries();
    const EntryStat manifestStat = folder.stat(manifestName);
    if (manifestStat.exists) {
        QString why;
        const std::optional<QByteArray> bytes =
            folder.readFile(manifestName, ExportManifest::kMaxBytes, &why);
        if (bytes)
            state->previous = ExportManifest::fromJson(*bytes, &why);
        if (!state->previous) {
            *error = QStringLiteral("%1 is not a MarkerLabel export manifest (%2); an export never "
                                    "overwrites it. Choose another folder")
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
            if (isSaveFileLeftover(entry) && folder.stat(entry).regular &&
                state->previous->stillOurs(ManifestFile{entry, false, true, 0, 0},
                                           folder.stat(entry)))
                state->leftovers << entry;
    } else {
        const bool onlyLeftovers =
            std::all_of(entries.cbegin(), entries.cend(), isSaveFileLeftover);
        if (!onlyLeftovers && !options.force) {
            *error = QStringLiteral("%1 is not empty and holds no earlier MarkerLabel export; "
                                    "choose another folder or use --force")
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
            *error = QStringLiteral(
                         "%1 is %2; MarkerLabel never writes through links. Choose another folder")
                         .arg(folder.filePath(sub), st.symlink ? QStringLiteral("a symbolic link")
                                                               : QStringLiteral("not a folder"));
            return false;
        }
    }
    for (const char *fixed : {"data.yaml", "classes.txt"}) {
        const QString name = QString::fromLatin1(fixed);
        if (folder.stat(name).exists && !state->removableNames.contains(name)) {
            *error =
                QStringLiteral("%1 was not written by MarkerLabel (or was changed since); an "
                               "export never overwrites "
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
        if ((!canonical.isEmpty() && canonical.startsWith(root)) ||
            spelled.startsWith(folder.path() + u'/')) {
            if (first.isEmpty())
                first = path;
            ++*count;
        }
    }
    return first;
}

// Final file stems: the planned ones, or the next free "name_N" where a file the export did not
// write (or no longer owns) has the name. Nothing is ever written over such a file.
QList<QString> chooseNames(const OutputFolder &folder, const ExportOptions &options,
                           const ExportPlan &plan, const FolderState &state, QStringList *renamed)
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
            *renamed << QStringLiteral("%1 -> %2 (a file that is not this export's has the name)")
                            .arg(item.name, candidate);
            name = candidate;
        }
        names << name;
    }
    return names;
}

// Lists the earlier export's files and the planned ones in a manifest first, so at every moment
// every file the export may have made is listed; then removes the earlier export's files (exactly
// those still its own), our temporaries and folders left empty.
bool prepareOutput(OutputFolder &folder, const ExportOptions &options, const ExportPlan &plan,
                   const FolderState &state, const QStringList &planned, qint64 startedNs,
                   QString *error)
{
    ExportManifest manifest;
    manifest.startedNs = startedNs;
    manifest.project = plan.projectFile;
    manifest.format = keyword(options.format);
    manifest.files = state.removable;
    const QSet<QString> plannedNames(planned.cbegin(), planned.cend());
    for (ManifestFile &f : manifest.files)
        f.planned =
            plannedNames.contains(f.path); // the old file, or the new one made after startedNs
    for (const QString &file : planned)
        if (!state.removableNames.contains(file))
            manifest.files.append(ManifestFile{file, false, true, 0, 0});
    if (!folder.replaceFile(QString::fromLatin1(DatasetExporter::kManifest), manifest.toJson(),
                            error))
        return false;
    for (const ManifestFile &f : state.removable)
        if (f.path != QLatin1String(DatasetExporter::kManifest) &&
            !folder.removeFile(f.path, error))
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
            if (entry.endsWith(QLatin1String(".cache")) &&
                folder.stat(QStringLiteral("labels/") + entry).regular)
                folder.removeFile(QStringLiteral("labels/") + entry, error);
    return true;
}

} // namespace markerlabel::exportfolder
