#pragma once

#include "evaluation/matching.h"

#include <QHash>
#include <QJsonObject>
#include <QStringList>

#include <optional>

namespace markerlabel {

struct SweepFrame {
    qint64 frameId = 0;
    QString displayName;
    double sharpness = -1;
    QList<GroundTruthMarker> truth;
};

struct SweepRow {
    QString method;                  // "model", "opencv_default", "opencv_robust"
    std::optional<double> threshold; // none for the OpenCV baselines (no confidence)
    MatchCounts counts;
};

struct SweepOptions {
    QList<double> thresholds{0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
    std::optional<double> maxMisidentification; // recommend under this ceiling, else best
                                                // recognition - misidentification
    double lowSharpness = 40;                   // sharpness buckets for the per-condition rates
    double highSharpness = 150;
    // A model was evaluated even if it detected nothing at all: its rows are then all misses.
    bool modelEvaluated = false;
};

struct SweepResult {
    QList<SweepRow> rows; // model rows in threshold order, then the baselines
    std::optional<double> recommended;
    QString recommendation; // how it was chosen
    struct Condition {
        QString bucket;
        QString method;
        std::optional<double> threshold;
        MatchCounts counts;
    };
    QList<Condition> conditions;
    QStringList modelRightOpencvMissed; // at the recommended threshold, frame display names
    QStringList opencvRightModelMissed;
    int frames = 0;
    // Ground-truth labels, and how many of them are accepted reads of the robust passes alone
    // (OpenCV's defaults did not read them): the robust baseline is partly measured against its
    // own output there, so its recognition rate is an upper bound.
    int truthLabels = 0;
    int truthFromRobustPasses = 0;

    QJsonObject toJson() const;
    QString
    truthWarning() const; // empty when the ground truth does not come from the robust passes
};

// The threshold sweep: recognition and misidentification rates of a model's detections at each
// confidence threshold, next to the OpenCV baselines, on frames with reviewed ground truth.
class Sweep
{
public:
    // "0.3:0.8:0.1" -> 0.3, 0.4, ..., 0.8 (inclusive); nullopt with *error otherwise.
    static std::optional<QList<double>> parseThresholds(const QString &text, QString *error);

    static SweepResult run(const QList<SweepFrame> &frames,
                           const QHash<qint64, QList<Detection>> &model,
                           const QHash<QString, QHash<qint64, QList<Detection>>> &baselines,
                           const SweepOptions &options);

    static QString csvHeader();
    static QString toCsv(const SweepResult &result);
    static bool write(const SweepResult &result, const QString &dir,
                      QString *error); // sweep.csv, sweep.json
};

} // namespace markerlabel
