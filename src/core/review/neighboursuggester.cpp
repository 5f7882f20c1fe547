#include "review/neighboursuggester.h"

#include "media/patchtracker.h"

#include <QMap>

namespace markerlabel {

SuggestionSummary NeighbourSuggester::run(ProjectStore *store, QString *error)
{
    SuggestionSummary summary;
    const QHash<qint64, QList<Label>> labels = store->labelsByFrame();
    QMap<qint64, QMap<int, Frame>> sequences; // sequence -> index -> frame
    for (const Frame &f : store->frames())
        if (f.sequenceId > 0)
            sequences[f.sequenceId].insert(f.sequenceIndex, f);

    QList<qint64> stale;
    QList<Label> fresh;
    QHash<qint64, QStringList> newFlags;
    for (const QMap<int, Frame> &sequence : std::as_const(sequences)) {
        const QList<Frame> frames = sequence.values();
        // Known positions per marker ID: labels a detector or a person made (not suggestions).
        QMap<int, QMap<int, Corners>> known; // marker -> position in sequence -> corners
        QList<int> counts;
        for (int i = 0; i < frames.size(); ++i) {
            int count = 0;
            for (const Label &l : labels.value(frames[i].id)) {
                if (l.source == LabelSource::Propagated && l.status == LabelStatus::Suggested) {
                    stale << l.id;
                    continue;
                }
                if (l.status == LabelStatus::Rejected || l.status == LabelStatus::Suggested)
                    continue;
                known[l.markerId].insert(i, l.corners);
                ++count;
            }
            counts << count;
        }
        for (auto m = known.cbegin(); m != known.cend(); ++m) {
            const QList<int> at = m.value().keys();
            for (qsizetype k = 0; k + 1 < at.size(); ++k) {
                const int a = at[k], b = at[k + 1];
                if (b - a < 2 || b - a > kMaxGap + 1)
                    continue;
                const Corners &ca = m.value().value(a), &cb = m.value().value(b);
                for (int i = a + 1; i < b; ++i) {
                    const Frame &f = frames[i];
                    if (f.reviewState != ReviewState::Unreviewed)
                        continue; // a person already decided about this frame
                    const double t = double(i - a) / (b - a);
                    Label s;
                    s.frameId = f.id;
                    s.markerId = m.key();
                    s.classIndex = -1; // filled below from the project's class map
                    for (int c = 0; c < 4; ++c)
                        s.corners[c] = ca[c] * (1 - t) + cb[c] * t;
                    s.box = boundingBox(s.corners);
                    // Linear interpolation misses where the camera sped up: look for the marker
                    // itself (as it looked in the nearer known frame) around the estimate.
                    const int nearer = (i - a) <= (b - i) ? a : b;
                    const QRectF knownBox = boundingBox(nearer == a ? ca : cb);
                    if (const std::optional<QPointF> found =
                            trackPatch(store->absolutePath(frames[nearer].path), knownBox,
                                       store->absolutePath(f.path), s.box.topLeft(),
                                       std::max(knownBox.width(), knownBox.height()) * 1.5)) {
                        const QPointF shift = *found - knownBox.topLeft();
                        for (int c = 0; c < 4; ++c)
                            s.corners[c] = (nearer == a ? ca : cb)[c] + shift;
                        s.box = boundingBox(s.corners);
                        s.pass = QStringLiteral("interpolated+tracked");
                    }
                    s.source = LabelSource::Propagated;
                    s.status = LabelStatus::Suggested;
                    if (s.pass.isEmpty())
                        s.pass = QStringLiteral("interpolated");
                    bool overlaps = false;
                    for (const Label &l : labels.value(f.id))
                        overlaps |= l.status != LabelStatus::Rejected &&
                                    l.source != LabelSource::Propagated && iou(l.box, s.box) >= 0.3;
                    if (!overlaps) {
                        fresh << s;
                        if (!f.flags.contains(QLatin1String(flag::MarkerVanished)) &&
                            !newFlags.value(f.id).contains(QLatin1String(flag::MarkerVanished)))
                            newFlags[f.id] << QLatin1String(flag::MarkerVanished);
                    }
                }
            }
        }
        for (int i = 1; i + 1 < frames.size(); ++i)
            if (counts[i] < counts[i - 1] && counts[i] < counts[i + 1] &&
                !frames[i].flags.contains(QLatin1String(flag::FewerThanNeighbours)) &&
                !newFlags.value(frames[i].id).contains(QLatin1String(flag::FewerThanNeighbours)))
                newFlags[frames[i].id] << QLatin1String(flag::FewerThanNeighbours);
    }
    const MarkerSet markers = store->markerSet().value_or(MarkerSet());
    for (Label &s : fresh)
        s.classIndex =
            markers.classFor(s.markerId).value_or(MarkerClass{s.markerId, 0, QString()}).classIndex;
    if (!store->replaceSuggestions(stale, fresh, newFlags)) {
        if (error)
            *error = store->lastError();
        return summary;
    }
    summary.suggestions = int(fresh.size());
    summary.flaggedFrames = int(newFlags.size());
    return summary;
}

} // namespace markerlabel
