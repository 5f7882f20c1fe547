#include "review/sequencebuilder.h"

#include <QHash>

#include <algorithm>
#include <cmath>

namespace markerlabel {

namespace {
constexpr int kWidth = 32;
constexpr int kHeight = 18;
constexpr int kMaxShiftX = 5;
constexpr int kMaxShiftY = 2;
// Neighbouring numbers in a series may skip a few (a dropped or deleted frame), no more.
constexpr qint64 kMaxSeriesGap = 3;

double correlationAt(const QByteArray &a, const QByteArray &b, int dx, int dy)
{
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int n = 0;
    for (int y = std::max(0, -dy); y < std::min(kHeight, kHeight - dy); ++y) {
        for (int x = std::max(0, -dx); x < std::min(kWidth, kWidth - dx); ++x) {
            const double va = uchar(a[y * kWidth + x]);
            const double vb = uchar(b[(y + dy) * kWidth + x + dx]);
            sa += va;
            sb += vb;
            saa += va * va;
            sbb += vb * vb;
            sab += va * vb;
            ++n;
        }
    }
    const double cov = sab - sa * sb / n;
    const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
    if (va < 1e-6 || vb < 1e-6) // flat images: continuous only if equally bright
        return std::abs(sa / n - sb / n) < 8 ? 1.0 : 0.0;
    return cov / std::sqrt(va * vb);
}
} // namespace

// The median gap between neighbouring members (already in order), at least 1.
static qint64 typicalGap(const QList<const FrameSignature *> &members)
{
    std::vector<qint64> gaps;
    for (qsizetype i = 1; i < members.size(); ++i)
        gaps.push_back(members[i]->groupOrder - members[i - 1]->groupOrder);
    if (gaps.empty())
        return 1;
    std::nth_element(gaps.begin(), gaps.begin() + qsizetype(gaps.size() / 2), gaps.end());
    return std::max<qint64>(1, gaps[gaps.size() / 2]);
}

double SequenceBuilder::similarity(const QByteArray &a, const QByteArray &b)
{
    if (a.size() != kWidth * kHeight || b.size() != a.size())
        return -1;
    double best = -1;
    for (int dy = -kMaxShiftY; dy <= kMaxShiftY; ++dy)
        for (int dx = -kMaxShiftX; dx <= kMaxShiftX; ++dx)
            best = std::max(best, correlationAt(a, b, dx, dy));
    return best;
}

QList<SequenceAssignment> SequenceBuilder::build(const QList<FrameSignature> &frames)
{
    QHash<QString, QList<const FrameSignature *>> groups;
    QStringList groupOrder;
    for (const FrameSignature &f : frames) {
        if (f.groupKey.isEmpty())
            continue;
        if (!groups.contains(f.groupKey))
            groupOrder.append(f.groupKey);
        groups[f.groupKey].append(&f);
    }
    QHash<qint64, SequenceAssignment> assigned;
    qint64 nextSequence = 1;
    for (const QString &key : groupOrder) {
        QList<const FrameSignature *> members = groups.value(key);
        std::stable_sort(members.begin(), members.end(),
                         [](const FrameSignature *a, const FrameSignature *b) {
                             return a->groupOrder < b->groupOrder;
                         });
        const bool isVideo = key.startsWith(QLatin1String("video:"));
        // A bag's frames are ordered by record time (ns): a gap of more than three typical
        // intervals (the robot stopped recording, or --every/--start cut) ends a sequence.
        const bool isBag = key.startsWith(QLatin1String("bag:"));
        const qint64 maxBagGap = isBag ? 3 * typicalGap(members) : 0;
        qsizetype runStart = 0;
        auto closeRun = [&](qsizetype end) {
            if (end - runStart >= kMinLength) {
                for (qsizetype i = runStart; i < end; ++i)
                    assigned.insert(members[i]->frameId,
                                    {members[i]->frameId, nextSequence, int(i - runStart)});
                ++nextSequence;
            }
        };
        for (qsizetype i = 1; i <= members.size(); ++i) {
            bool continuous = false;
            if (i < members.size()) {
                const qint64 gap = members[i]->groupOrder - members[i - 1]->groupOrder;
                continuous =
                    (isVideo || (isBag ? gap <= maxBagGap : gap <= kMaxSeriesGap)) &&
                    similarity(members[i - 1]->signature, members[i]->signature) >= kMinSimilarity;
            }
            if (!continuous) {
                closeRun(i);
                runStart = i;
            }
        }
    }
    QList<SequenceAssignment> result;
    result.reserve(frames.size());
    for (const FrameSignature &f : frames)
        result.append(assigned.value(f.frameId, SequenceAssignment{f.frameId, 0, -1}));
    return result;
}

} // namespace markerlabel
