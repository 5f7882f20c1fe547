#include "export/datasetvalidator.h"

#include "files/regularfile.h"
#include "media/imageio.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QImageReader>
#include <QSet>

namespace markerlabel {

namespace {
// Problems, at most `limit` of them (a broken dataset would list every file).
struct Problems {
    QStringList list;
    int limit;
    void add(const QString &text)
    {
        if (list.size() < limit)
            list << text;
    }
};

// Ultralytics' label path: the last "/images/" of the image's path becomes "/labels/".
std::optional<QString> labelPathOf(const QString &image)
{
    const qsizetype at = image.lastIndexOf(QLatin1String("/images/"));
    if (at < 0)
        return std::nullopt;
    return QDir::cleanPath(image.left(at) + QStringLiteral("/labels/") +
                           QFileInfo(image.mid(at + 8)).path() + u'/' +
                           QFileInfo(image).completeBaseName() + QStringLiteral(".txt"));
}

// Every line: the format's column count, numbers Ultralytics accepts, a class under nc, no
// duplicate row.
void checkLabelFile(const QString &labelFile, YoloFormat format, int nc, Problems &problems)
{
    QString why;
    const auto lines = YoloFormatIo::readTextLines(labelFile, &why);
    if (!lines) {
        problems.add(QStringLiteral("%1: cannot read (%2)").arg(labelFile, why));
        return;
    }
    QSet<QString> seen;
    for (const auto &[lineNumber, line] : *lines) {
        const QString at = QStringLiteral("%1 line %2").arg(labelFile).arg(lineNumber);
        const qsizetype columns = line.count(u' ') + 1;
        if (columns != YoloFormatIo::columns(format)) {
            problems.add(QStringLiteral("%1: %2 columns, %3 needs %4")
                             .arg(at)
                             .arg(columns)
                             .arg(keyword(format))
                             .arg(YoloFormatIo::columns(format)));
            continue;
        }
        QString parseError;
        const std::optional<YoloLabel> parsed =
            YoloFormatIo::parseLine(line, QSize(1, 1), &parseError);
        if (!parsed)
            problems.add(QStringLiteral("%1: %2").arg(at, parseError));
        else if (parsed->classIndex >= nc)
            problems.add(QStringLiteral("%1: class %2 but nc is %3")
                             .arg(at)
                             .arg(parsed->classIndex)
                             .arg(nc));
        if (seen.contains(line))
            problems.add(QStringLiteral("%1: duplicate row").arg(at));
        seen.insert(line);
    }
}

// One image: readable, over 9 px, with a derivable label path; its label file, if any.
void checkImage(const QString &image, YoloFormat format, int nc, Problems &problems)
{
    QImageReader reader(image);
    reader.setAutoTransform(true);
    const QSize size = reader.size();
    if (!size.isValid())
        problems.add(QStringLiteral("%1: image cannot be read").arg(image));
    else if (size.width() <= 9 || size.height() <= 9)
        problems.add(QStringLiteral("%1: image is %2x%3, not over 9 px")
                         .arg(image)
                         .arg(size.width())
                         .arg(size.height()));
    const std::optional<QString> labelFile = labelPathOf(image);
    if (!labelFile)
        problems.add(
            QStringLiteral("%1: no '/images/' in the path, so no label path can be derived")
                .arg(image));
    else if (QFileInfo::exists(*labelFile)) // none: a background image
        checkLabelFile(*labelFile, format, nc, problems);
}
} // namespace

QStringList DatasetValidator::validate(const QString &datasetDir, YoloFormat format, int limit)
{
    Problems problems{{}, limit};
    const QDir root(datasetDir);
    const QString yamlPath = root.filePath(QStringLiteral("data.yaml"));
    QFile yamlFile;
    QString problem;
    if (!openRegularFile(yamlPath, yamlFile, &problem)) {
        problems.add(QStringLiteral("%1: cannot read: %2").arg(yamlPath, problem));
        return problems.list;
    }
    QString error;
    const std::optional<YoloFormatIo::DataYaml> yaml =
        YoloFormatIo::readDataYaml(QString::fromUtf8(yamlFile.readAll()), &error);
    if (!yaml) {
        problems.add(QStringLiteral("%1: %2").arg(yamlPath, error));
        return problems.list;
    }
    const int nc = int(yaml->names.size());
    for (const char *required : {"train", "val"})
        if (!yaml->splits.contains(QString::fromLatin1(required)))
            problems.add(
                QStringLiteral("%1: no '%2' entry").arg(yamlPath, QString::fromLatin1(required)));
    const QDir base(yaml->path.isEmpty() ? root.path()
                                         : QDir(root.path()).absoluteFilePath(yaml->path));
    for (auto it = yaml->splits.cbegin(); it != yaml->splits.cend(); ++it) {
        for (const QString &entry : it.value()) {
            const QString imagesDir = base.absoluteFilePath(entry);
            QDirIterator files(imagesDir, QDir::Files, QDirIterator::Subdirectories);
            int images = 0;
            while (files.hasNext()) {
                const QString image = files.next();
                if (!hasImageSuffix(image))
                    continue;
                ++images;
                checkImage(image, format, nc, problems);
            }
            if (images == 0)
                problems.add(
                    QStringLiteral("%1: split '%2' has no images").arg(imagesDir, it.key()));
        }
    }
    return problems.list;
}

} // namespace markerlabel
