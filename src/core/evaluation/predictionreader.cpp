#include "evaluation/predictionreader.h"

#include "export/yoloformat.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <cmath>

namespace markerlabel {

std::optional<Detection> PredictionReader::parseLine(const QString &line, QSize size,
                                                     const QHash<int, int> &classToMarker,
                                                     QString *error)
{
    const std::optional<YoloLabel> parsed =
        YoloFormatIo::parseLine(line, size, error, nullptr, YoloLine::Prediction);
    if (!parsed)
        return std::nullopt;
    if (!classToMarker.contains(parsed->classIndex)) {
        if (error)
            *error = QStringLiteral("class %1 is not in the model's class names")
                         .arg(parsed->classIndex);
        return std::nullopt;
    }
    return Detection{classToMarker.value(parsed->classIndex), boundingBox(parsed->corners),
                     parsed->confidence};
}

PredictionReadResult PredictionReader::read(const QString &dir,
                                            const QList<PredictionFrame> &frames,
                                            const QHash<int, int> &classToMarker)
{
    PredictionReadResult result;
    if (!QFileInfo(dir).isDir()) {
        result.error = QStringLiteral("%1 is not a folder of prediction files").arg(dir);
        return result;
    }
    QHash<QString, const PredictionFrame *> byStem;
    for (const PredictionFrame &f : frames) {
        const QString stem = QFileInfo(f.displayName).completeBaseName();
        if (const PredictionFrame *other = byStem.value(stem)) {
            result.error = QStringLiteral("frames %1 and %2 share the stem '%3', so their "
                                          "prediction files cannot be told apart")
                               .arg(other->displayName, f.displayName, stem);
            return result;
        }
        byStem.insert(stem, &f);
    }
    for (const PredictionFrame &f : frames) {
        QList<Detection> &list = result.detections[f.frameId];
        const QString path = QDir(dir).filePath(QFileInfo(f.displayName).completeBaseName() +
                                                QStringLiteral(".txt"));
        if (!QFileInfo::exists(path))
            continue; // Ultralytics writes no file for an image without detections
        QString why;
        const auto lines = YoloFormatIo::readTextLines(path, &why);
        if (!lines) {
            result.problems << QStringLiteral("%1: cannot read (%2)").arg(path, why);
            continue;
        }
        for (const YoloFormatIo::TextLine &line : *lines) {
            QString message;
            const std::optional<Detection> d =
                parseLine(line.text, f.size, classToMarker, &message);
            if (d)
                list.append(*d);
            else
                result.problems
                    << QStringLiteral("%1 line %2: %3").arg(path).arg(line.number).arg(message);
        }
    }
    return result;
}

} // namespace markerlabel
