#include "review/neighboursuggester.h"

#include "media/patchtracker.h"

#include <QMap>
#include <QtConcurrent/QtConcurrentMap>

namespace markerlabel {

namespace {
// One pass over the project's sequences: the stale suggestions to drop, the fresh ones and the
// flags to add, written in one go at the end.
struct SuggestionRun {
    ProjectStore *store;
    QHash<qint64, QList<Label>> labels;
    QList<qint64> stale;
    QList<Label> fresh;
    QHash<qint64, QStringList> newFlags;

    void addFlag(const Frame &f, const char *name)
    {
        const QLatin1String flagName(name);
        if (!f.flags.contains(flagName) && !newFlags.value(f.id).contains(flagName))
            newFlags[f.id] << flagName;
    }

    // Known positions per marker ID: labels a detector or a person made (not suggestions);
    // earlier propagated suggestions are stale. `counts` gets the labels per frame.
    QMap<int, QMap<int, Corners>> knownPositions(const QList<Frame> &frames, QList<int> *counts)
    {
        QMap<int, QMap<int, Corners>> known; // marker -> position in sequence -> corners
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
            *counts << count;
        }
        return known;
    }

    // A suggestion waiting for the marker's own patch to be looked for (decoding two frames:
    // done for all gaps at once, on every core).
    struct Pending {
        Label suggestion; // interpolated
        Frame frame;
        QString fromImage, toImage;
        Corners from; // the marker in the nearer known frame
    };
    QList<Pending> pending;

    // The marker between its known corners `ca` (frame a) and `cb` (frame b), in frame i.
    Pending suggestionAt(const QList<Frame> &frames, int markerId, int i, int a, const Corners &ca,
                         int b, const Corners &cb) const
    {
        const Frame &f = frames[i];
        const double t = double(i - a) / (b - a);
        Label s;
        s.frameId = f.id;
        s.markerId = markerId;
        s.classIndex = -1; // filled from the project's class map at the end
        for (int c = 0; c < 4; ++c)
            s.corners[c] = ca[c] * (1 - t) + cb[c] * t;
        s.box = boundingBox(s.corners);
        s.source = LabelSource::Propagated;
        s.status = LabelStatus::Suggested;
        s.pass = QStringLiteral("interpolated");
        const int nearer = (i - a) <= (b - i) ? a : b;
        return {s, f, store->absolutePath(frames[nearer].path), store->absolutePath(f.path),
                nearer == a ? ca : cb};
    }

    // Linear interpolation misses where the camera sped up: look for the marker itself (as it
    // looked in the nearer known frame) around the estimate.
    static Label tracked(const Pending &p, const QHash<QString, cv::Mat> &images)
    {
        Label s = p.suggestion;
        const QRectF knownBox = boundingBox(p.from);
        if (const std::optional<QPointF> found =
                trackPatch(images.value(p.fromImage), knownBox, images.value(p.toImage),
                           s.box.topLeft(), std::max(knownBox.width(), knownBox.height()) * 1.5)) {
            const QPointF shift = *found - knownBox.topLeft();
            for (int c = 0; c < 4; ++c)
                s.corners[c] = p.from[c] + shift;
            s.box = boundingBox(s.corners);
            s.pass = QStringLiteral("interpolated+tracked");
        }
        return s;
    }

    // Suggestions in the unreviewed frames of a gap of at most kMaxGap frames.
    void fillGaps(const QList<Frame> &frames, int markerId, const QMap<int, Corners> &positions)
    {
        const QList<int> at = positions.keys();
        for (qsizetype k = 0; k + 1 < at.size(); ++k) {
            const int a = at[k], b = at[k + 1];
            if (b - a < 2 || b - a > NeighbourSuggester::kMaxGap + 1)
                continue;
            for (int i = a + 1; i < b; ++i)
                if (frames[i].reviewState == ReviewState::Unreviewed) // else a person decided
                    pending << suggestionAt(frames, markerId, i, a, positions.value(a), b,
                                            positions.value(b));
        }
    }

    // Where no label of the frame covers the tracked place, the suggestion stands. In blocks,
    // each image of a block decoded once (neighbouring gaps share frames); a block's images at
    // half size stay under 64 MB at 1280x720.
    void trackPending()
    {
        constexpr qsizetype block = 128;
        QList<Label> found;
        for (qsizetype first = 0; first < pending.size(); first += block) {
            const QList<Pending> part = pending.mid(first, block);
            QStringList paths;
            for (const Pending &p : part)
                paths << p.fromImage << p.toImage;
            paths.removeDuplicates();
            const QList<cv::Mat> decoded = QtConcurrent::blockingMapped(paths, halvedForTracking);
            QHash<QString, cv::Mat> images;
            for (qsizetype k = 0; k < paths.size(); ++k)
                images.insert(paths[k], decoded[k]);
            found << QtConcurrent::blockingMapped(
                part, [&images](const Pending &p) { return tracked(p, images); });
        }
        for (qsizetype k = 0; k < pending.size(); ++k) {
            const Label &s = found[k];
            bool overlaps = false;
            for (const Label &l : labels.value(s.frameId))
                overlaps |= l.status != LabelStatus::Rejected &&
                            l.source != LabelSource::Propagated && iou(l.box, s.box) >= 0.3;
            if (!overlaps) {
                fresh << s;
                addFlag(pending[k].frame, flag::MarkerVanished);
            }
        }
        pending.clear();
    }

    void sequence(const QList<Frame> &frames)
    {
        QList<int> counts;
        const QMap<int, QMap<int, Corners>> known = knownPositions(frames, &counts);
        for (auto m = known.cbegin(); m != known.cend(); ++m)
            fillGaps(frames, m.key(), m.value());
        for (int i = 1; i + 1 < frames.size(); ++i)
            if (counts[i] < counts[i - 1] && counts[i] < counts[i + 1])
                addFlag(frames[i], flag::FewerThanNeighbours);
    }
};
} // namespace

SuggestionSummary NeighbourSuggester::run(ProjectStore *store, QString *error)
{
    SuggestionSummary summary;
    SuggestionRun run{store, store->labelsByFrame(), {}, {}, {}, {}};
    QMap<qint64, QMap<int, Frame>> sequences; // sequence -> index -> frame
    for (const Frame &f : store->frames())
        if (f.sequenceId > 0)
            sequences[f.sequenceId].insert(f.sequenceIndex, f);
    for (const QMap<int, Frame> &frames : std::as_const(sequences))
        run.sequence(frames.values());
    run.trackPending();
    const MarkerSet markers = store->markerSet().value_or(MarkerSet());
    for (Label &s : run.fresh)
        s.classIndex =
            markers.classFor(s.markerId).value_or(MarkerClass{s.markerId, 0, QString()}).classIndex;
    if (!store->replaceSuggestions(run.stale, run.fresh, run.newFlags)) {
        if (error)
            *error = store->lastError();
        return summary;
    }
    summary.suggestions = int(run.fresh.size());
    summary.flaggedFrames = int(run.newFlags.size());
    return summary;
}

} // namespace markerlabel
