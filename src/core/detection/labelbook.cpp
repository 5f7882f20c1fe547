// One marker per place, and the book of labels and hints the later stages add to.

#include "detection/detectionstages.h"
#include "detection/quadmeasures.h"

#include <QSet>

#include <algorithm>

namespace markerlabel {

using namespace quads;

LabelBook::LabelBook(const StageContext &ctx, FrameDetection &result, bool frameBlurred)
    : m_ctx(ctx)
    , m_result(result)
    , m_frameBlurred(frameBlurred)
{}

void LabelBook::addLabel(int id, const aruco::Quad &quad, LabelStatus status, const QString &pass,
                         std::optional<bool> blurred)
{
    const std::optional<MarkerClass> cls = m_ctx.markers().classFor(id);
    Label label;
    label.frameId = m_result.frameId;
    label.markerId = id;
    label.classIndex = cls->classIndex;
    label.corners = toCorners(quad);
    label.box = boundingBox(label.corners);
    label.source = LabelSource::Aruco;
    label.status = status;
    label.pass = pass;
    m_result.labels.append(label);
    m_blurredMarker |=
        blurred ? *blurred : blurredEdges(m_ctx.gray, quad, m_ctx.params.plain.blurredEdge);
    const double margin = m_ctx.params.flags.borderMargin;
    if (label.box.left() < margin || label.box.top() < margin ||
        label.box.right() > m_ctx.gray.cols - 1 - margin ||
        label.box.bottom() > m_ctx.gray.rows - 1 - margin)
        m_atBorder = true;
}

void LabelBook::addHint(const char *reason, const aruco::Quad &quad)
{
    m_result.hints.append({QLatin1String(reason), toCorners(quad)});
}

qsizetype LabelBook::hintCount(const char *reason) const
{
    return std::count_if(m_result.hints.cbegin(), m_result.hints.cend(),
                         [&](const ReviewHint &h) { return h.reason == QLatin1String(reason); });
}

bool LabelBook::decodedAt(const aruco::Quad &quad) const
{
    return overlapsAny(quad, labelled) || overlapsAny(quad, misread);
}

bool LabelBook::labelledAt(const aruco::Quad &quad) const
{
    return overlapsAny(quad, labelled);
}

void LabelBook::addPendingSuggestions()
{
    for (const PendingSuggestion &s : pending) {
        if (s.confirmed)
            continue;
        addLabel(s.id, s.quad, LabelStatus::Suggested, s.pass);
        labelled.push_back(s.quad);
    }
    pending.clear();
}

namespace {
// For a place no plain read covers: the weaker passes must read the same ID on at least two
// different images (half size, restored half, restored quarter) to make an automatic label; one
// image alone makes a suggestion; passes that disagree make nothing (Rejected: no wrong IDs).
LabelStatus agreement(const StageContext &ctx, const Restorations &r,
                      const std::vector<Candidate> &candidates, const std::vector<size_t> &cluster,
                      const Candidate &best, QString *pass)
{
    QSet<int> idsSeen;
    QSet<QString> passes;
    QSet<int> viewsSeen;
    for (size_t k : cluster) {
        idsSeen.insert(candidates[k].id);
        passes.insert(candidates[k].pass);
        viewsSeen.insert(candidates[k].view);
    }
    if (idsSeen.size() > 1)
        return LabelStatus::Rejected; // the passes disagree: not safe to label
    QStringList names(passes.cbegin(), passes.cend());
    names.sort();
    *pass = names.join(u'+');
    if (viewsSeen.size() >= 2)
        return LabelStatus::Auto;
    // A second image agreeing by soft decoding (a different decoder on a different image)
    // makes the two the rule asks for.
    for (size_t v = 0; v < r.views.size() && ctx.on(rule::SoftLabels); ++v) {
        if (viewsSeen.contains(int(v)) || (v == kFullView && best.view == kFullView))
            continue;
        const aruco::CodeScore check =
            ctx.parts.scorer.score(r.views[v].image, scaled(best.quad, r.views[v].scale));
        if (softRead(check, ctx.params.soft) && check.id == best.id) {
            *pass += u'+' + QLatin1String(r.views[v].soft);
            return LabelStatus::Auto;
        }
    }
    if (const QString check = checkOnFrameRestored(ctx, r, best.quad, best.id, best.view);
        !check.isEmpty()) {
        *pass += u'+' + check;
        return LabelStatus::Auto;
    }
    return LabelStatus::Suggested;
}

// OpenCV reads spurious IDs off small blobs: below the smallest side a read is kept only where
// its own code fits the cells clearly (and no other code does).
bool clearSmallRead(const StageContext &ctx, const Candidate &best)
{
    const DetectionParams::PlainRead &p = ctx.params.plain;
    const aruco::CodeScore check = ctx.parts.scorer.score(ctx.gray, best.quad);
    return shortestSide(best.quad) >= ctx.params.gate.smallestReadable && check.id == best.id &&
           check.fit >= p.smallFit && check.margin >= p.smallMargin &&
           check.borderDark >= ctx.params.soft.border;
}
} // namespace

void labelCandidates(const StageContext &ctx, const PlainReads &plain, const Restorations &r,
                     LabelBook &book)
{
    std::vector<Candidate> candidates = plain.candidates;
    candidates.insert(candidates.end(), r.candidates.begin(), r.candidates.end());
    std::vector<bool> used(candidates.size(), false);
    for (size_t i = 0; i < candidates.size(); ++i) {
        if (used[i])
            continue;
        std::vector<size_t> cluster{i};
        used[i] = true;
        for (size_t j = i + 1; j < candidates.size(); ++j)
            if (!used[j] &&
                boxIou(candidates[i].quad, candidates[j].quad) >= ctx.params.plain.samePlaceIou) {
                cluster.push_back(j);
                used[j] = true;
            }
        const auto plainIt = std::find_if(cluster.begin(), cluster.end(),
                                          [&](size_t k) { return candidates[k].plain; });
        const Candidate &best = candidates[plainIt != cluster.end() ? *plainIt : cluster.front()];
        QString pass = best.pass;
        const LabelStatus status = plainIt != cluster.end()
                                       ? LabelStatus::Auto
                                       : agreement(ctx, r, candidates, cluster, best, &pass);
        if (status == LabelStatus::Rejected)
            continue;
        // One image's read waits for soft decoding, which may read the place on two images
        // (from another image's square, better fitted to the cells than this pass's).
        const bool pending = status == LabelStatus::Suggested;
        // A weak pass reading an ID outside the whitelist misread the place: no unread square
        // either, but it may still be a covered or cut marker of the set.
        if (!best.plain && !ctx.markers().allows(best.id)) {
            book.misread.push_back(best.quad);
            continue;
        }
        // A small blob read unclearly may lie inside a marker the frame's searches still look
        // for (a covered marker's light cells read as another ID), so it only keeps soft
        // decoding away from it, like a misread.
        if (shortestSide(best.quad) < ctx.params.plain.minMarkerSide) {
            if (!clearSmallRead(ctx, best)) {
                book.misread.push_back(best.quad);
                if (best.plain && ctx.markers().allows(best.id) &&
                    ctx.on(rule::SmallMarkerHints)) // there, for a person to label
                    book.addHint(flag::SmallMarker, best.quad);
                continue;
            }
            pass += QStringLiteral("+checked_small"); // its own code fits clearly
        }
        if (!pending)
            book.labelled.push_back(best.quad); // a place some pass decoded is no unread square
        if (!ctx.markers().allows(best.id)) {   // OpenCV's read of a foreign marker
            book.result().ignored.append({best.id, toCorners(best.quad)});
            continue;
        }
        if (pending)
            book.pending.push_back({best.id, best.quad, pass});
        else
            book.addLabel(best.id, best.quad, status, pass,
                          best.plain ? std::optional<bool>(best.blurred) : std::nullopt);
    }
}

} // namespace markerlabel
