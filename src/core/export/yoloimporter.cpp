#include "export/yoloimporter.h"

#include "detection/framedetector.h"
#include "export/datasetsplitter.h"
#include "export/exportmanifest.h"
#include "export/yoloformat.h"
#include "files/regularfile.h"
#include "media/imageio.h"
#include "media/naturalsort.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QSet>

namespace markerlabel {

namespace {
// An image of the dataset as it is on disk: its size as shown (EXIF orientation applied, as
// detection and display see it), from the header alone, and its identity for the export check.
struct DatasetImage {
    QSize size;
    FileIdentity file;
    QString error;
};

DatasetImage readDatasetImage(const QString &path)
{
    DatasetImage image;
    const std::optional<QByteArray> bytes =
        readRegularFile(path, kMaxImageFileBytes, &image.error, &image.file);
    if (!bytes)
        return image;
    const ImageHeader header = checkImageFile(path, *bytes);
    if (!header.ok) {
        image.error = header.error;
        return image;
    }
    image.size = orientedSize(*bytes, header.size);
    return image;
}
} // namespace

namespace {
// A split entry as Ultralytics resolves it: relative to the dataset root; a "../" that leads
// nowhere is tried without it (Roboflow writes "../train/images" beside train/).
QString resolveSplit(const QDir &base, const QString &entry)
{
    const QString direct = QDir::cleanPath(base.absoluteFilePath(entry));
    if (QFileInfo::exists(direct) || !entry.startsWith(QLatin1String("../")))
        return direct;
    return QDir::cleanPath(base.absoluteFilePath(entry.mid(3)));
}

// The images of one split entry: a folder (walked) or a .txt list of image paths.
QStringList imagesOf(const QString &entry, QStringList *problems)
{
    QStringList images;
    const QFileInfo info(entry);
    if (info.isFile() && entry.endsWith(QLatin1String(".txt"), Qt::CaseInsensitive)) {
        QString problem;
        const std::optional<QByteArray> list =
            readRegularFile(entry, YoloImporter::kMaxLabelFileBytes, &problem);
        if (!list) {
            *problems << QStringLiteral("%1: cannot read the image list: %2").arg(entry, problem);
            return images;
        }
        const QDir parent = info.absoluteDir();
        for (const QByteArray &raw : list->split('\n'))
            if (const QString line = QString::fromUtf8(raw).trimmed(); !line.isEmpty())
                images << QDir::cleanPath(parent.absoluteFilePath(line));
        return images;
    }
    QDirIterator it(entry, QDir::Files | QDir::System, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString path = it.next();
        if (hasImageSuffix(path))
            images << path;
    }
    naturalSort(images);
    return images;
}

// Label path as Ultralytics derives it: the last /images/ becomes /labels/, the suffix .txt.
QString labelPathOf(const QString &image)
{
    const qsizetype at = image.lastIndexOf(QLatin1String("/images/"));
    if (at < 0)
        return {};
    return QDir::cleanPath(image.left(at) + QStringLiteral("/labels/") + image.mid(at + 8))
               .section(u'.', 0, -2) +
           QStringLiteral(".txt");
}

enum class LabelRead { Ok, Missing, Bad };

// Reads one label file into labels; a bad line names the file and line.
LabelRead readLabels(const QString &labelPath, QSize size, const QHash<int, MarkerClass> &classes,
                     QList<Label> *labels, YoloImportSummary &s)
{
    const QFileInfo info(labelPath);
    if (labelPath.isEmpty() || (!info.exists() && !info.isSymLink()))
        return LabelRead::Missing;
    if (!info.isFile()) {
        s.problems << QStringLiteral(
                          "%1: not a regular file (a FIFO, device or broken link); frame skipped")
                          .arg(labelPath);
        return LabelRead::Bad;
    }
    if (info.size() > YoloImporter::kMaxLabelFileBytes) {
        s.problems << QStringLiteral(
                          "%1: %2 MB, more than a label file may have (%3 MB); frame skipped")
                          .arg(labelPath)
                          .arg(info.size() >> 20)
                          .arg(YoloImporter::kMaxLabelFileBytes >> 20);
        return LabelRead::Bad;
    }
    QString why;
    const auto lines = YoloFormatIo::readTextLines(labelPath, &why);
    if (!lines) {
        s.problems << QStringLiteral("%1: cannot read (%2); frame skipped").arg(labelPath, why);
        return LabelRead::Bad;
    }
    QSet<QString> seen;
    for (const auto &[lineNumber, line] : *lines) {
        if (seen.contains(line)) { // Ultralytics drops duplicate rows too
            ++s.duplicateLines;
            continue;
        }
        seen.insert(line);
        QString message;
        const std::optional<YoloLabel> parsed = YoloFormatIo::parseLine(line, size, &message);
        if (!parsed || !classes.contains(parsed->classIndex)) {
            s.problems << QStringLiteral("%1 line %2: %3; frame skipped")
                              .arg(labelPath)
                              .arg(lineNumber)
                              .arg(parsed ? QStringLiteral("class %1 is not in the class names")
                                                .arg(parsed->classIndex)
                                          : message);
            return LabelRead::Bad; // the frame is skipped whole, so no marker in it goes unlabelled
        }
        Label l;
        l.markerId = classes.value(parsed->classIndex).markerId;
        l.classIndex = classes.value(parsed->classIndex).classIndex;
        l.corners = parsed->corners;
        l.box = boundingBox(l.corners);
        l.source = LabelSource::Manual;
        l.status = LabelStatus::Accepted;
        l.pass = QStringLiteral("import");
        labels->append(l);
    }
    return LabelRead::Ok;
}

std::optional<YoloFormatIo::DataYaml> readDatasetDescription(const QDir &root, QDir *base,
                                                             YoloImportSummary &s, QString *error)
{
    YoloFormatIo::DataYaml yaml;
    const QString yamlPath = root.filePath(QStringLiteral("data.yaml"));
    *base = root;
    if (QFileInfo::exists(yamlPath)) {
        QString message;
        const std::optional<QByteArray> text =
            readRegularFile(yamlPath, YoloImporter::kMaxLabelFileBytes, &message);
        if (!text) {
            *error = QStringLiteral("cannot read %1: %2").arg(yamlPath, message);
            return std::nullopt;
        }
        const std::optional<YoloFormatIo::DataYaml> parsed =
            YoloFormatIo::readDataYaml(QString::fromUtf8(*text), &message);
        if (!parsed) {
            *error = QStringLiteral("%1: %2").arg(yamlPath, message);
            return std::nullopt;
        }
        yaml = *parsed;
        // The folder data.yaml is in wins when its splits are there: a copied and edited dataset
        // must not silently import the original that `path:` still names.
        auto splitsThere = [&](const QDir &dir) {
            for (auto it = yaml.splits.cbegin(); it != yaml.splits.cend(); ++it)
                for (const QString &entry : it.value())
                    if (QFileInfo::exists(resolveSplit(dir, entry)))
                        return true;
            return false;
        };
        if (!yaml.path.isEmpty() && !splitsThere(root)) {
            const QDir named(root.absoluteFilePath(yaml.path));
            if (named.exists() && splitsThere(named)) {
                *base = named;
                s.notes << QStringLiteral(
                               "%1: the splits were read from %2, the folder its 'path:' names")
                               .arg(yamlPath, named.absolutePath());
            }
        }
    } else {
        const QString classesPath = root.filePath(QStringLiteral("classes.txt"));
        QString problem;
        const std::optional<QByteArray> classes =
            QFileInfo::exists(classesPath)
                ? readRegularFile(classesPath, YoloImporter::kMaxLabelFileBytes, &problem)
                : std::nullopt;
        if (!classes) {
            *error =
                problem.isEmpty()
                    ? QStringLiteral("%1 has neither data.yaml nor classes.txt").arg(root.path())
                    : QStringLiteral("cannot read %1: %2").arg(classesPath, problem);
            return std::nullopt;
        }
        int index = 0;
        for (const QByteArray &line : classes->split('\n'))
            if (!line.trimmed().isEmpty())
                yaml.names.insert(index++, QString::fromUtf8(line.trimmed()));
        for (const char *split : {"train", "val", "test"})
            if (root.exists(QStringLiteral("images/") + QString::fromLatin1(split)))
                yaml.splits.insert(QString::fromLatin1(split),
                                   {QStringLiteral("images/") + QString::fromLatin1(split)});
    }
    return yaml;
}
} // namespace

namespace {
// The marker set the dataset's labels are read for. A MarkerLabel export's manifest names the
// dictionary its IDs belong to: into a project of another, nothing is imported (the IDs would
// be taken for other markers); a project that names no set yet takes the dataset's (its IDs,
// where the class names are IDs). Other datasets are read for the project's set, else RCLL's.
std::optional<MarkerSet> markersFor(const ProjectStore &store, const QString &datasetDir,
                                    const YoloFormatIo::DataYaml &yaml, QString *error)
{
    const std::optional<ExportManifest> manifest = ExportManifest::read(datasetDir, nullptr);
    const QString dictionary = manifest ? manifest->dictionary : QString();
    if (const std::optional<MarkerSet> own = store.markerSet()) {
        if (!dictionary.isEmpty() && dictionary != own->dictionary()) {
            *error = QStringLiteral("%1 was exported for %2 markers, but %3 is labelled for %4; "
                                    "its IDs would be taken for other markers, so nothing was "
                                    "imported (import it into a project of %2)")
                         .arg(datasetDir, dictionary, store.filePath(), own->dictionary());
            return std::nullopt;
        }
        return own;
    }
    const MarkerSet fallback = store.markerSetOrDefault();
    if (dictionary.isEmpty() || dictionary == fallback.dictionary())
        return fallback;
    if (!isKnownDictionary(dictionary)) {
        *error = QStringLiteral("%1 names the dictionary '%2', which OpenCV does not know; nothing "
                                "was imported")
                     .arg(datasetDir, dictionary);
        return std::nullopt;
    }
    QList<int> ids;
    for (const QString &name : yaml.names) {
        bool isId = false;
        const int id = name.toInt(&isId);
        if (!isId || id < 0) {
            *error = QStringLiteral("%1 was exported for %2 markers, but its class '%3' is no "
                                    "marker ID; nothing was imported")
                         .arg(datasetDir, dictionary, name);
            return std::nullopt;
        }
        ids << id;
    }
    return MarkerSet::fromIds(dictionary, ids);
}

// Dataset class index -> project class: an integer name is the marker ID, any other a class
// name of the project. nullopt (with the reason) when a class is not a marker of the project.
std::optional<QHash<int, MarkerClass>> classMapOf(const QMap<int, QString> &names,
                                                  const MarkerSet &markers,
                                                  const QString &datasetDir, QString *error)
{
    QHash<int, MarkerClass> classes;
    for (auto it = names.cbegin(); it != names.cend(); ++it) {
        const std::optional<MarkerClass> cls = markers.classForDatasetName(it.value());
        if (!cls) {
            *error =
                QStringLiteral("class %1 '%2' of %3 is not a marker of this project (an ID in its "
                               "whitelist or a name such as C-CS1-O); nothing was imported")
                    .arg(it.key())
                    .arg(it.value(), datasetDir);
            return std::nullopt;
        }
        classes.insert(it.key(), *cls);
    }
    return classes;
}

// One import: the project, the dataset's classes, what is known, what was done.
struct ImportRun {
    ProjectStore *store;
    QHash<int, MarkerClass> classes;
    YoloImportSummary &s;
    const std::function<bool()> &keepGoing;
    QSet<QString> known;                  // images already in the project
    QHash<QByteArray, QString> byContent; // their content hashes -> one of them
    QSet<QString> sourceFolders;          // recorded as sources in this run
    QString error;                        // set: stop, nothing more is imported

    enum class Added { No, Background, Labelled };

    // One image with its labels as a reviewed frame.
    Added addImage(const QString &image, const QString &imagesDir, const QString &split)
    {
        const DatasetImage read = readDatasetImage(image);
        if (!read.size.isValid()) {
            s.problems << QStringLiteral("%1: %2").arg(image, read.error);
            return Added::No;
        }
        // The same bytes as a frame the project has (a dataset copied into itself, an image in
        // two splits): one frame, or the export would put it in two splits.
        if (const auto same = byContent.constFind(read.file.hash); same != byContent.cend()) {
            s.notes
                << QStringLiteral("%1: the same image as %2; not imported again").arg(image, *same);
            ++s.alreadyInProject;
            return Added::No;
        }
        QList<Label> labels;
        const LabelRead labelRead = readLabels(labelPathOf(image), read.size, classes, &labels, s);
        if (labelRead == LabelRead::Bad)
            return Added::No;
        // The image's folder is a source of the project: an export copies only such frames.
        const QString folder = QFileInfo(image).absolutePath();
        if (!sourceFolders.contains(folder)) {
            if (!store->addSources({Source{SourceKind::Folder, folder, {}, {}}})) {
                error = QStringLiteral("cannot record %1 in %2: %3")
                            .arg(folder, store->filePath(), store->lastError());
                return Added::No;
            }
            sourceFolders.insert(folder);
        }
        NewFrame frame;
        frame.absolutePath = image;
        frame.displayName = QFileInfo(imagesDir).isDir() ? QDir(imagesDir).relativeFilePath(image)
                                                         : QFileInfo(image).fileName();
        if (!store->addImportedFrame(
                frame, read.size.width(), read.size.height(),
                labels.isEmpty() ? ReviewState::Negative : ReviewState::Reviewed,
                splitFromString(split) ? split : QString(), labels, nullptr, read.file)) {
            error = QStringLiteral("cannot add %1 to %2: %3")
                        .arg(image, store->filePath(), store->lastError());
            return Added::No;
        }
        known.insert(QDir::cleanPath(image));
        byContent.insert(read.file.hash, image);
        ++s.frames;
        s.labels += int(labels.size());
        s.backgrounds += labels.isEmpty() ? 1 : 0;
        return labelRead == LabelRead::Ok ? Added::Labelled : Added::Background;
    }

    // Label files of a split folder that no image of it has: named, so none is lost unseen.
    void nameLabelsWithoutImage(const QString &imagesDir, const QStringList &images)
    {
        if (!QFileInfo(imagesDir).isDir())
            return;
        const QString labelsDir =
            QFileInfo(labelPathOf(imagesDir + QStringLiteral("/x.jpg"))).path();
        if (labelsDir.isEmpty() || !QFileInfo(labelsDir).isDir())
            return;
        QSet<QString> expected;
        for (const QString &image : images)
            expected.insert(labelPathOf(image));
        QStringList orphans;
        QDirIterator it(labelsDir, {QStringLiteral("*.txt")}, QDir::Files,
                        QDirIterator::Subdirectories);
        while (it.hasNext())
            if (const QString file = QDir::cleanPath(it.next()); !expected.contains(file))
                orphans << file;
        std::sort(orphans.begin(), orphans.end());
        for (const QString &file : orphans)
            s.notes << QStringLiteral("%1: a label file without its image; not read").arg(file);
    }

    // Every image of one split folder (or list file); false when the import must stop.
    bool addFolder(const QString &imagesDir, const QString &split)
    {
        int withLabels = 0, backgrounds = 0;
        const QStringList images = imagesOf(imagesDir, &s.problems);
        nameLabelsWithoutImage(imagesDir, images);
        for (const QString &image : images) {
            if (keepGoing && !keepGoing()) {
                error = QStringLiteral("interrupted after %1 frames; run again to import the rest")
                            .arg(s.frames);
                return false;
            }
            if (known.contains(QDir::cleanPath(image))) {
                ++s.alreadyInProject;
                continue;
            }
            const Added added = addImage(image, imagesDir, split);
            if (!error.isEmpty())
                return false;
            withLabels += added == Added::Labelled ? 1 : 0;
            backgrounds += added == Added::Background ? 1 : 0;
        }
        // Counted from what was imported: images left out (unreadable, bad labels) are named in
        // the problems instead.
        if (backgrounds > 0 && withLabels == 0)
            s.notes << QStringLiteral("%1: no label file for any of its %2 imported images (no "
                                      "labels/ folder beside images/?); they were imported as "
                                      "reviewed backgrounds")
                           .arg(imagesDir)
                           .arg(backgrounds);
        return true;
    }
};
} // namespace

bool YoloImporter::import(ProjectStore *store, const QString &datasetDir,
                          YoloImportSummary *summary, QString *error,
                          const std::function<bool()> &keepGoing)
{
    YoloImportSummary local;
    YoloImportSummary &s = summary ? *summary : local;
    auto fail = [&](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    const QDir root(datasetDir);
    if (!root.exists())
        return fail(QStringLiteral("%1 does not exist").arg(datasetDir));
    QDir base;
    QString message;
    const std::optional<YoloFormatIo::DataYaml> yaml =
        readDatasetDescription(root, &base, s, &message);
    if (!yaml)
        return fail(message);
    if (yaml->splits.isEmpty())
        return fail(QStringLiteral("%1 names no split (train, val or test) and has no "
                                   "images/train, images/val or images/test")
                        .arg(datasetDir));
    const std::optional<MarkerSet> set = markersFor(*store, root.absolutePath(), *yaml, &message);
    if (!set)
        return fail(message);
    const MarkerSet &markers = *set;
    const std::optional<QHash<int, MarkerClass>> classes =
        classMapOf(yaml->names, markers, datasetDir, &message);
    if (!classes)
        return fail(message);
    if (!store->markerSet())
        store->setMarkerSet(markers);

    ImportRun run{store, *classes, s, keepGoing, {}, {}, {}, {}};
    for (const Frame &f : store->frames()) {
        run.known.insert(store->absolutePath(f.path));
        if (f.file.known())
            run.byContent.insert(f.file.hash, store->absolutePath(f.path));
    }
    int foundFolders = 0;
    for (auto split = yaml->splits.cbegin(); split != yaml->splits.cend(); ++split) {
        for (const QString &entry : split.value()) {
            const QString imagesDir = resolveSplit(base, entry);
            if (!QFileInfo::exists(imagesDir)) {
                s.problems << QStringLiteral(
                                  "%1: the %2 split's folder does not exist (from '%3' in %4)")
                                  .arg(imagesDir, split.key(), entry, datasetDir);
                continue;
            }
            ++foundFolders;
            if (!run.addFolder(imagesDir, split.key()))
                return fail(run.error);
        }
    }
    if (s.duplicateLines > 0)
        s.notes << QStringLiteral("%1 duplicate label lines were read once").arg(s.duplicateLines);
    if (foundFolders == 0)
        return fail(
            QStringLiteral("none of the split folders of %1 exists; nothing was imported (%2)")
                .arg(datasetDir, s.problems.join(QStringLiteral("; "))));
    return true;
}

} // namespace markerlabel
