#pragma once

#include "evaluation/matching.h"

#include <QHash>
#include <QSize>
#include <QStringList>

#include <optional>

namespace markerlabel {

struct PredictionFrame {
    qint64 frameId = 0;
    QString displayName; // Ultralytics names prediction files after the image's stem
    QSize size;
};

struct PredictionReadResult {
    QHash<qint64, QList<Detection>> detections; // every frame asked for; none = no detection
    QStringList problems;                       // "file line N: what", skipped lines
    QString error;                              // fatal: e.g. a stem shared by two frames
};

// Reads `yolo predict save_txt=True save_conf=True` output: one DIR/<stem>.txt per image with
// lines `cls cx cy w h conf` (OBB: `cls x1 y1 .. x4 y4 conf`), %g numbers, possibly appended
// twice; no file means no detection. `classToMarker` maps the model's class index to a marker ID.
class PredictionReader
{
public:
    static PredictionReadResult read(const QString &dir, const QList<PredictionFrame> &frames,
                                     const QHash<int, int> &classToMarker);
    // One line; nullopt with *error on malformed input.
    static std::optional<Detection> parseLine(const QString &line, QSize imageSize,
                                              const QHash<int, int> &classToMarker, QString *error);
};

} // namespace markerlabel
