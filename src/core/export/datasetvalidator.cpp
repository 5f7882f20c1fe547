#include "export/datasetvalidator.h"

#include "media/imageio.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QImageReader>
#include <QSet>

namespace markerlabel {

QStringList DatasetValidator::validate(const QString &datasetDir, YoloFormat format, int limit)
{
    QStringList problems;
    auto problem = [&](const QString &text) {
        if (problems.size() < limit)
            problems << text;
    };
    const QDir root(datasetDir);
    QFile yamlFile(root.filePath(QStringLiteral("data.yaml")));
    if (!yamlFile.open(QIODevice::ReadOnly)) {
        problem(QStringLiteral("%1: cannot read").arg(yamlFile.fileName()));
        return problems;
    }
    QString error;
    const std::optional<YoloFormatIo::DataYaml> yaml =
        YoloFormatIo::readDataYaml(QString::fromUtf8(yamlFile.readAll()), &error);
    if (!yaml) {
        problem(QStringLiteral("%1: %2").arg(yamlFile.fileName(), error));
        return problems;
    }
    const int nc = int(yaml->names.size());
    for (const char *required : {"train", "val"})
        if (!yaml->splits.contains(QString::fromLatin1(required)))
            problem(QStringLiteral("%1: no '%2' entry")
                        .arg(yamlFile.fileName(), QString::fromLatin1(required)));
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
                QImageReader reader(image);
                reader.setAutoTransform(true);
                const QSize size = reader.size();
                if (!size.isValid())
                    problem(QStringLiteral("%1: image cannot be read").arg(image));
                else if (size.width() <= 9 || size.height() <= 9)
                    problem(QStringLiteral("%1: image is %2x%3, not over 9 px")
                                .arg(image)
                                .arg(size.width())
                                .arg(size.height()));
                const qsizetype at = image.lastIndexOf(QLatin1String("/images/"));
                if (at < 0) {
                    problem(QStringLiteral(
                                "%1: no '/images/' in the path, so no label path can be derived")
                                .arg(image));
                    continue;
                }
                const QString labelPath = image.left(at) + QStringLiteral("/labels/") +
                                          QFileInfo(image.mid(at + 8)).path() + u'/' +
                                          QFileInfo(image).completeBaseName() +
                                          QStringLiteral(".txt");
                const QString labelFile = QDir::cleanPath(labelPath);
                if (!QFileInfo::exists(labelFile))
                    continue; // a background image
                QString why;
                const auto lines = YoloFormatIo::readTextLines(labelFile, &why);
                if (!lines) {
                    problem(QStringLiteral("%1: cannot read (%2)").arg(labelFile, why));
                    continue;
                }
                QSet<QString> seen;
                for (const auto &[lineNumber, line] : *lines) {
                    const qsizetype columns = line.count(u' ') + 1;
                    if (columns != YoloFormatIo::columns(format)) {
                        problem(QStringLiteral("%1 line %2: %3 columns, %4 needs %5")
                                    .arg(labelFile)
                                    .arg(lineNumber)
                                    .arg(columns)
                                    .arg(keyword(format))
                                    .arg(YoloFormatIo::columns(format)));
                        continue;
                    }
                    QString parseError;
                    const std::optional<YoloLabel> parsed =
                        YoloFormatIo::parseLine(line, QSize(1, 1), &parseError);
                    if (!parsed)
                        problem(QStringLiteral("%1 line %2: %3")
                                    .arg(labelFile)
                                    .arg(lineNumber)
                                    .arg(parseError));
                    else if (parsed->classIndex >= nc)
                        problem(QStringLiteral("%1 line %2: class %3 but nc is %4")
                                    .arg(labelFile)
                                    .arg(lineNumber)
                                    .arg(parsed->classIndex)
                                    .arg(nc));
                    if (seen.contains(line))
                        problem(QStringLiteral("%1 line %2: duplicate row")
                                    .arg(labelFile)
                                    .arg(lineNumber));
                    seen.insert(line);
                }
            }
            if (images == 0)
                problem(QStringLiteral("%1: split '%2' has no images").arg(imagesDir, it.key()));
        }
    }
    return problems;
}

} // namespace markerlabel
