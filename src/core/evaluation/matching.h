#pragma once

#include "domain/detection.h"
#include "domain/types.h"

#include <QList>
#include <QRectF>

namespace markerlabel {

struct GroundTruthMarker {
    int markerId = 0;
    QRectF box;
};

struct MatchCounts {
    int correct = 0;
    int wrongId = 0;
    int falseDetections = 0;
    int missed = 0;
    int groundTruth = 0;
    int detections = 0;

    MatchCounts &operator+=(const MatchCounts &o);
    // correct / ground truth, 0 when there is no ground truth
    double recognitionRate() const { return groundTruth ? double(correct) / groundTruth : 0.0; }
    // (wrong ID + false detections) / detections, 0 when there is no detection
    double misidentificationRate() const
    {
        return detections ? double(wrongId + falseDetections) / detections : 0.0;
    }
    friend bool operator==(const MatchCounts &, const MatchCounts &) = default;
};

// The matching rule (../shared/CONTEXT.md): detections at or above `threshold`, in order of
// falling confidence, each take the still-unmatched ground-truth marker with the highest
// IoU >= 0.5, whatever its ID; same ID is correct, another ID a wrong ID; an unmatched detection
// is a false detection, an unmatched marker is missed. Exact duplicates count once.
MatchCounts matchFrame(const QList<GroundTruthMarker> &truth, QList<Detection> detections,
                       double threshold);

} // namespace markerlabel
