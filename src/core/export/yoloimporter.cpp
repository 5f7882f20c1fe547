#include "export/yoloimporter.h"

#include "export/datasetsplitter.h"
#include "export/yoloformat.h"
#include "media/imageio.h"
#include "media/naturalsort.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QImageIOHandler>
#include <QImageReader>

namespace markerlabel {

namespace {
QSize orientedSize(const QString &path)
{
    QImageReader reader(path);
    reader.setAutoTransform(true);
    QSize size = reader.size();
    if (reader.transformation() & QImageIOHandler::TransformationRotate90)
        size.transpose();
    return size;
}
} // namespace

bool YoloImporter::import(ProjectStore *store, const QString &datasetDir, YoloImportSummary *summary, QString *error)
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

    // Class names and splits from data.yaml, else classes.txt with the usual folders.
    YoloFormatIo::DataYaml yaml;
    const QString yamlPath = root.filePath(QStringLiteral("data.yaml"));
    QDir base = root;
    if (QFile::exists(yamlPath)) {
        QFile file(yamlPath);
        if (!file.open(QIODevice::ReadOnly))
            return fail(QStringLiteral("cannot read %1").arg(yamlPath));
        QString message;
        const std::optional<YoloFormatIo::DataYaml> parsed = YoloFormatIo::readDataYaml(QString::fromUtf8(file.readAll()), &message);
        if (!parsed)
            return fail(QStringLiteral("%1: %2").arg(yamlPath, message));
        yaml = *parsed;
        // `path` may point to where the dataset was made; the folder it is in now wins if that is gone.
        if (!yaml.path.isEmpty() && QDir(root.absoluteFilePath(yaml.path)).exists())
            base = QDir(root.absoluteFilePath(yaml.path));
    } else {
        QFile file(root.filePath(QStringLiteral("classes.txt")));
        if (!file.open(QIODevice::ReadOnly))
            return fail(QStringLiteral("%1 has neither data.yaml nor classes.txt").arg(datasetDir));
        int index = 0;
        for (const QByteArray &line : file.readAll().split('\n'))
            if (!line.trimmed().isEmpty())
                yaml.names.insert(index++, QString::fromUtf8(line.trimmed()));
        for (const char *split : {"train", "val", "test"})
            if (root.exists(QStringLiteral("images/") + QString::fromLatin1(split)))
                yaml.splits.insert(QString::fromLatin1(split), {QStringLiteral("images/") + QString::fromLatin1(split)});
    }

    const MarkerSet markers = store->markerSet().value_or(*MarkerSet::preset(QStringLiteral("rcll")));
    if (!store->markerSet())
        store->setMarkerSet(markers);
    QHash<int, MarkerClass> classes; // dataset class index -> project class
    for (auto it = yaml.names.cbegin(); it != yaml.names.cend(); ++it) {
        bool isNumber = false;
        const int id = it.value().toInt(&isNumber);
        const std::optional<MarkerClass> cls = isNumber ? markers.classFor(id) : markers.classForName(it.value());
        if (!cls)
            return fail(QStringLiteral("class %1 '%2' of %3 is not a marker of this project (an ID in its whitelist or a name such as C-CS1-O); nothing was imported")
                            .arg(it.key())
                            .arg(it.value(), datasetDir));
        classes.insert(it.key(), *cls);
    }

    QSet<QString> known;
    for (const Frame &f : store->frames())
        known.insert(store->absolutePath(f.path));
    for (auto split = yaml.splits.cbegin(); split != yaml.splits.cend(); ++split) {
        for (const QString &entry : split.value()) {
            const QString imagesDir = base.absoluteFilePath(entry);
            QStringList images;
            QDirIterator it(imagesDir, QDir::Files, QDirIterator::Subdirectories);
            while (it.hasNext()) {
                const QString path = it.next();
                if (hasImageSuffix(path))
                    images << path;
            }
            naturalSort(images);
            for (const QString &image : images) {
                if (known.contains(QDir::cleanPath(image))) {
                    ++s.alreadyInProject;
                    continue;
                }
                const QSize size = orientedSize(image);
                if (!size.isValid()) {
                    s.problems << QStringLiteral("%1: image cannot be read").arg(image);
                    continue;
                }
                const qsizetype at = image.lastIndexOf(QLatin1String("/images/"));
                const QString labelPath = at < 0 ? QString()
                                                 : QDir::cleanPath(image.left(at) + QStringLiteral("/labels/") + image.mid(at + 8))
                                                       .section(u'.', 0, -2) + QStringLiteral(".txt");
                QList<Label> labels;
                bool bad = false;
                QFile labelFile(labelPath);
                if (!labelPath.isEmpty() && labelFile.open(QIODevice::ReadOnly)) {
                    int lineNumber = 0;
                    for (const QByteArray &raw : labelFile.readAll().split('\n')) {
                        ++lineNumber;
                        const QString line = QString::fromUtf8(raw).trimmed();
                        if (line.isEmpty())
                            continue;
                        QString message;
                        const std::optional<YoloLabel> parsed = YoloFormatIo::parseLine(line, size, &message);
                        if (!parsed || !classes.contains(parsed->classIndex)) {
                            s.problems << QStringLiteral("%1 line %2: %3")
                                              .arg(labelPath)
                                              .arg(lineNumber)
                                              .arg(parsed ? QStringLiteral("class %1 is not in the class names").arg(parsed->classIndex) : message);
                            bad = true;
                            break;
                        }
                        Label l;
                        l.markerId = classes.value(parsed->classIndex).markerId;
                        l.classIndex = classes.value(parsed->classIndex).classIndex;
                        l.corners = parsed->corners;
                        l.box = boundingBox(l.corners);
                        l.source = LabelSource::Manual;
                        l.status = LabelStatus::Accepted;
                        l.pass = QStringLiteral("import");
                        labels << l;
                    }
                }
                if (bad)
                    continue; // the frame is skipped whole, so no marker in it goes unlabelled
                NewFrame frame;
                frame.absolutePath = image;
                frame.displayName = QDir(imagesDir).relativeFilePath(image);
                if (!store->addImportedFrame(frame, size.width(), size.height(),
                                             labels.isEmpty() ? ReviewState::Negative : ReviewState::Reviewed,
                                             splitFromString(split.key()) ? split.key() : QString(), labels)) {
                    return fail(QStringLiteral("cannot add %1 to %2: %3").arg(image, store->filePath(), store->lastError()));
                }
                known.insert(QDir::cleanPath(image));
                ++s.frames;
                s.labels += int(labels.size());
                s.backgrounds += labels.isEmpty() ? 1 : 0;
            }
        }
    }
    return true;
}

} // namespace markerlabel
