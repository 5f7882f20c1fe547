#include "evaluation/matching.h"

#include <algorithm>

namespace markerlabel {

MatchCounts &MatchCounts::operator+=(const MatchCounts &o)
{
    correct += o.correct;
    wrongId += o.wrongId;
    falseDetections += o.falseDetections;
    missed += o.missed;
    groundTruth += o.groundTruth;
    detections += o.detections;
    return *this;
}

double iou(const QRectF &a, const QRectF &b)
{
    const QRectF i = a.intersected(b);
    const double inter = i.isValid() ? i.width() * i.height() : 0.0;
    const double uni = a.width() * a.height() + b.width() * b.height() - inter;
    return uni > 0 ? inter / uni : 0.0;
}

MatchCounts matchFrame(const QList<GroundTruthMarker> &truth, QList<Detection> detections, double threshold)
{
    detections.erase(std::remove_if(detections.begin(), detections.end(),
                                    [&](const Detection &d) { return d.confidence < threshold; }),
                     detections.end());
    // Exact duplicates (Ultralytics appends to existing files) count once.
    QList<Detection> unique;
    for (const Detection &d : detections)
        if (!unique.contains(d))
            unique.append(d);
    std::stable_sort(unique.begin(), unique.end(), [](const Detection &a, const Detection &b) { return a.confidence > b.confidence; });
    MatchCounts counts;
    counts.groundTruth = int(truth.size());
    counts.detections = int(unique.size());
    QList<bool> taken(truth.size(), false);
    for (const Detection &d : unique) {
        qsizetype best = -1;
        double bestIou = -1;
        for (qsizetype i = 0; i < truth.size(); ++i) {
            if (taken[i])
                continue;
            const double overlap = iou(d.box, truth[i].box);
            if (overlap >= 0.5 && overlap > bestIou) {
                bestIou = overlap;
                best = i;
            }
        }
        if (best < 0) {
            ++counts.falseDetections;
            continue;
        }
        taken[best] = true;
        if (truth[best].markerId == d.markerId)
            ++counts.correct;
        else
            ++counts.wrongId;
    }
    counts.missed = int(std::count(taken.cbegin(), taken.cend(), false));
    return counts;
}

} // namespace markerlabel
