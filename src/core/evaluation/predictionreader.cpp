#include "evaluation/predictionreader.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>

#include <cmath>

namespace markerlabel {

std::optional<Detection> PredictionReader::parseLine(const QString &line, QSize size, const QHash<int, int> &classToMarker,
                                                     QString *error)
{
    auto fail = [&](const QString &message) -> std::optional<Detection> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    const QStringList parts = line.simplified().split(u' ', Qt::SkipEmptyParts);
    if (parts.size() != 6 && parts.size() != 10)
        return fail(QStringLiteral("%1 columns; expected 'cls cx cy w h conf' (6) or OBB with conf (10)").arg(parts.size()));
    bool ok = false;
    const int cls = parts[0].toInt(&ok);
    if (!ok || cls < 0)
        return fail(QStringLiteral("class '%1' is not a non-negative integer").arg(parts[0]));
    if (!classToMarker.contains(cls))
        return fail(QStringLiteral("class %1 is not in the model's class names").arg(cls));
    QList<double> v;
    for (qsizetype i = 1; i < parts.size(); ++i) {
        const double x = parts[i].toDouble(&ok);
        if (!ok || !std::isfinite(x))
            return fail(QStringLiteral("'%1' is not a number").arg(parts[i]));
        v << x;
    }
    const double conf = v.last();
    if (conf < 0 || conf > 1)
        return fail(QStringLiteral("confidence %1 is outside [0, 1]").arg(parts.last()));
    for (qsizetype i = 0; i + 1 < v.size(); ++i)
        if (v[i] < -0.5 || v[i] > 1.5)
            return fail(QStringLiteral("coordinate %1 is not normalised").arg(parts[i + 1]));
    Detection d;
    d.markerId = classToMarker.value(cls);
    d.confidence = conf;
    const double w = size.width(), h = size.height();
    if (parts.size() == 6) {
        d.box = QRectF((v[0] - v[2] / 2) * w, (v[1] - v[3] / 2) * h, v[2] * w, v[3] * h);
    } else {
        double minX = 1e18, minY = 1e18, maxX = -1e18, maxY = -1e18;
        for (int i = 0; i < 4; ++i) {
            minX = std::min(minX, v[2 * i] * w);
            maxX = std::max(maxX, v[2 * i] * w);
            minY = std::min(minY, v[2 * i + 1] * h);
            maxY = std::max(maxY, v[2 * i + 1] * h);
        }
        d.box = QRectF(QPointF(minX, minY), QPointF(maxX, maxY));
    }
    return d;
}

PredictionReadResult PredictionReader::read(const QString &dir, const QList<PredictionFrame> &frames,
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
            result.error = QStringLiteral("frames %1 and %2 share the stem '%3', so their prediction files cannot be told apart")
                               .arg(other->displayName, f.displayName, stem);
            return result;
        }
        byStem.insert(stem, &f);
    }
    for (const PredictionFrame &f : frames) {
        QList<Detection> &list = result.detections[f.frameId];
        QFile file(QDir(dir).filePath(QFileInfo(f.displayName).completeBaseName() + QStringLiteral(".txt")));
        if (!file.exists())
            continue; // Ultralytics writes no file for an image without detections
        if (!file.open(QIODevice::ReadOnly)) {
            result.problems << QStringLiteral("%1: cannot read").arg(file.fileName());
            continue;
        }
        int lineNumber = 0;
        for (const QByteArray &raw : file.readAll().split('\n')) {
            ++lineNumber;
            const QString line = QString::fromUtf8(raw).trimmed();
            if (line.isEmpty())
                continue;
            QString message;
            const std::optional<Detection> d = parseLine(line, f.size, classToMarker, &message);
            if (!d) {
                result.problems << QStringLiteral("%1 line %2: %3").arg(file.fileName()).arg(lineNumber).arg(message);
                continue;
            }
            list.append(*d);
        }
    }
    return result;
}

} // namespace markerlabel
