#include "evaluation/matching.h"

#include <QSet>

#include <algorithm>
#include <cmath>
#include <numeric>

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

namespace {
// The bytes of a detection, to find exact duplicates in one pass.
QByteArray keyOf(const Detection &d)
{
    const double values[] = {double(d.markerId), d.box.x(),      d.box.y(),
                             d.box.width(),      d.box.height(), d.confidence};
    return QByteArray(reinterpret_cast<const char *>(values), sizeof values);
}
} // namespace

MatchCounts matchFrame(const QList<GroundTruthMarker> &truth, QList<Detection> detections,
                       double threshold)
{
    detections.erase(std::remove_if(detections.begin(), detections.end(),
                                    [&](const Detection &d) { return d.confidence < threshold; }),
                     detections.end());
    // Exact duplicates (Ultralytics appends to existing files) count once.
    QList<Detection> unique;
    QSet<QByteArray> seen;
    seen.reserve(detections.size());
    for (const Detection &d : std::as_const(detections)) {
        const QByteArray key = keyOf(d);
        if (!seen.contains(key)) {
            seen.insert(key);
            unique.append(d);
        }
    }
    std::stable_sort(unique.begin(), unique.end(), [](const Detection &a, const Detection &b) {
        return a.confidence > b.confidence;
    });
    MatchCounts counts;
    counts.groundTruth = int(truth.size());
    counts.detections = int(unique.size());
    // Markers sorted by their left edge: IoU >= 0.5 needs the marker's left edge within
    // [left - 2w, left + w] of the detection's (its width is at most twice the detection's), so
    // each detection looks at its neighbours only, not at every marker.
    QList<qsizetype> byLeft(truth.size());
    std::iota(byLeft.begin(), byLeft.end(), 0);
    std::sort(byLeft.begin(), byLeft.end(),
              [&](qsizetype a, qsizetype b) { return truth[a].box.left() < truth[b].box.left(); });
    QList<double> lefts;
    for (qsizetype i : byLeft)
        lefts << truth[i].box.left();
    QList<bool> taken(truth.size(), false);
    for (const Detection &d : std::as_const(unique)) {
        const double w = std::abs(d.box.width()), margin = 1e-9 * (1 + std::abs(d.box.left()));
        const auto from =
            std::lower_bound(lefts.cbegin(), lefts.cend(), d.box.left() - 2 * w - margin);
        qsizetype best = -1;
        double bestIou = -1;
        for (auto it = from; it != lefts.cend() && *it <= d.box.left() + w + margin; ++it) {
            const qsizetype i = byLeft[it - lefts.cbegin()];
            if (taken[i])
                continue;
            const double overlap = iou(d.box, truth[i].box);
            // Ties go to the marker listed first, as a scan in list order would choose.
            if (overlap >= 0.5 && (overlap > bestIou || (overlap == bestIou && i < best))) {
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
