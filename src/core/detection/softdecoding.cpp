// The squares no pass read, and soft decoding of them on every image the passes looked at.

#include "detection/detectionstages.h"
#include "detection/quadmeasures.h"
#include "detection/quadrefine.h"

#include <QSet>

#include <algorithm>

namespace markerlabel {

using namespace quads;

Outlines traceOutlines(const FrameMeasures &m, const Restorations &r)
{
    Outlines o;
    o.halfMean = quadrefine::localMean(m.half);
    o.half = quadrefine::darkOutlines(m.half, o.halfMean, quadrefine::kOpenCvDarkerBy);
    if (!r.restored.empty()) {
        o.restoredMean = quadrefine::localMean(r.restored);
        o.restored =
            quadrefine::darkOutlines(r.restored, o.restoredMean, quadrefine::kOpenCvDarkerBy);
    }
    return o;
}

namespace {
// Squares with a covered corner, which no detector pass returns: completed, fitted to the
// marker's edge on the full image and handed to soft decoding like OpenCV's rejected squares.
void addClippedSquares(const StageContext &ctx, const FrameMeasures &m, const Outlines &o,
                       const LabelBook &book, UnreadSquares &out)
{
    out.firstCompleted = out.squares.size();
    for (const aruco::Quad &q : quadrefine::findClippedSquares(
             o.half, m.half.size(), ctx.params.gate.smallestReadable / 2.0)) {
        const aruco::Quad rough = scaled(q, 2.0);
        if (book.labelledAt(rough) ||
            quadrefine::edgeContrast(ctx.gray, rough) < ctx.params.soft.clippedEdgeContrast)
            continue; // read already, or no dark square in a light margin: not worth fitting
        const aruco::Quad square = quadrefine::refine(ctx.gray, rough);
        if (book.labelledAt(square))
            continue;
        // Where a pass misread the place, the cover may be what it read: the covered test
        // (flag only) looks again, soft decoding (labels) does not.
        if (!overlapsAny(square, book.misread))
            out.squares.push_back(square);
        out.clipped.push_back(square);
    }
}

// Dark regions of a restored image (`toFull`: its scale to the frame), as rectangles fitted to
// their edges there: a streaked marker, restored, shows its light margin again, but ringing and
// its own light cells leave its outline ragged, and OpenCV's polygon test drops it.
void addRestoredSquares(const StageContext &ctx, const cv::Mat &image,
                        const std::vector<std::vector<cv::Point>> &outlines, double toFull,
                        const LabelBook &book, UnreadSquares &out)
{
    if (image.empty())
        return;
    for (const aruco::Quad &rough : quadrefine::darkRectangles(
             outlines, image.size(), ctx.params.gate.smallestReadable / 2.0)) {
        if (book.decodedAt(scaled(rough, toFull)) ||
            quadrefine::edgeContrast(image, rough) < ctx.params.soft.restoredRoughContrast)
            continue;
        const aruco::Quad square = scaled(quadrefine::refine(image, rough), toFull);
        if (!book.decodedAt(square))
            out.squares.push_back(square);
    }
}
} // namespace

UnreadSquares collectUnread(const StageContext &ctx, const FrameMeasures &m,
                            const PlainReads &plain, const Restorations &r, const Outlines &o,
                            const LabelBook &book)
{
    UnreadSquares out;
    out.squares = plain.rejected;
    out.squares.insert(out.squares.end(), r.rejected.begin(), r.rejected.end());
    // Completed squares on texture fit some code of 1024: only where the whitelist constrains.
    if (ctx.constrained && ctx.on(rule::ClippedSquares))
        addClippedSquares(ctx, m, o, book, out);
    // Restoring a sharp frame makes textures ring into squares; only a blurred one's restored
    // dark regions are worth fitting. The restored quarter as well, where a long streak leaves
    // less ringing.
    if (book.blurred() && ctx.on(rule::RestoredSquares)) {
        addRestoredSquares(ctx, r.restored, o.restored, 2.0, book, out);
        if (!r.refocused.empty())
            addRestoredSquares(ctx, r.refocused, quadrefine::darkOutlines(r.refocused), 2.0, book,
                               out);
        if (!r.restoredQuarter.empty())
            addRestoredSquares(ctx, r.restoredQuarter, quadrefine::darkOutlines(r.restoredQuarter),
                               4.0, book, out);
    }
    return out;
}

namespace {
bool hint(const aruco::CodeScore &s, const DetectionParams::SoftDecoding &p)
{
    return s.id >= 0 && s.fit >= p.hintFit && s.margin >= p.hintMargin && s.borderDark >= p.border;
}

// On a blurred frame a marker's cells fit several codes alike, so the whitelisted one need not
// lead: enough that it fits well, close to the best code of the whole dictionary, inside a dark
// border. `fitPerId` as CodeScorer gave it with `s`.
bool blurredHint(const aruco::CodeScore &s, const std::vector<double> &fitPerId,
                 const MarkerSet &markers, const DetectionParams::SoftDecoding &p)
{
    if (s.id < 0 || s.borderDark < p.blurredHintBorder)
        return false;
    const double allowedFit = bestAllowedFit(fitPerId, markers);
    return allowedFit >= p.blurredHintFit && allowedFit >= s.fit - p.blurredHintLead;
}

struct Place {
    aruco::Quad quad;
    QSet<int> ids;
    QSet<int> viewsRead;
    QStringList passes;
    bool foreign = false; // a clear read of a code outside the whitelist
    bool hinted = false;
    bool blurredHinted = false; // evidence only, weaker still: never takes a place from a square
    int tries = 1;              // the squares scored here
    bool readSomething() const { return !ids.isEmpty() || hinted || foreign; }
};

// Every view's reading of one square.
Place readPlace(const StageContext &ctx, const Restorations &r, const aruco::Quad &q,
                bool blurredAndConstrained)
{
    const DetectionParams::SoftDecoding &p = ctx.params.soft;
    std::vector<double> fits;
    Place place{q, {}, {}, {}};
    for (size_t v = 0; v < r.views.size(); ++v) {
        const aruco::Quad inView = scaled(q, r.views[v].scale);
        if (shortestSide(inView) < ctx.params.gate.smallestReadable / 2.0)
            continue;
        const aruco::CodeScore read = ctx.parts.scorer.score(
            r.views[v].image, inView, blurredAndConstrained ? &fits : nullptr, p.border);
        const bool whitelisted = ctx.markers().allows(read.id);
        // Unconstrained, a read is a hint only where it would have been a clear soft read.
        place.hinted |= whitelisted && (ctx.constrained ? hint(read, p) : softRead(read, p)) &&
                        ctx.on(rule::SoftHints);
        place.blurredHinted |= blurredAndConstrained && ctx.on(rule::BlurredHints) &&
                               blurredHint(read, fits, ctx.markers(), p);
        if (!softRead(read, p) || !ctx.on(rule::SoftLabels))
            continue;
        if (!whitelisted) {
            place.foreign = true;
            continue;
        }
        place.ids.insert(read.id);
        place.viewsRead.insert(int(v));
        place.passes << QLatin1String(r.views[v].soft);
        place.quad = scaled(read.corners, 1.0 / r.views[v].scale);
    }
    return place;
}

// One place per marker-sized spot: a place that read nothing is scored again with its next
// squares, up to squares_per_place (the windows and images fit a blurred marker's outline
// differently); past that only a completed square may take over.
std::vector<Place> readPlaces(const StageContext &ctx, const Restorations &r,
                              const UnreadSquares &unread, const LabelBook &book)
{
    const bool blurredAndConstrained = ctx.constrained && book.blurred();
    std::vector<Place> places;
    for (size_t u = 0; u < unread.squares.size(); ++u) {
        const aruco::Quad &q = unread.squares[u];
        if (!plausibleSquare(q, ctx.params.gate.smallestReadable) || book.decodedAt(q))
            continue;
        const auto same = std::find_if(places.begin(), places.end(), [&](const Place &p) {
            return boxIou(p.quad, q) >= ctx.params.plain.samePlaceIou;
        });
        if (same != places.end() &&
            ((u < unread.firstCompleted && same->tries >= ctx.params.soft.squaresPerPlace) ||
             same->readSomething()))
            continue;
        if (same != places.end())
            ++same->tries;
        Place place = readPlace(ctx, r, q, blurredAndConstrained);
        if (same == places.end()) {
            places.push_back(place);
        } else if (place.readSomething()) {
            place.blurredHinted |= same->blurredHinted;
            place.tries = same->tries;
            *same = place;
        }
    }
    return places;
}
} // namespace

void softDecode(const StageContext &ctx, const Restorations &r, const UnreadSquares &unread,
                LabelBook &book)
{
    for (const Place &p : readPlaces(ctx, r, unread, book)) {
        const bool read = ctx.constrained && p.ids.size() == 1 && !p.foreign;
        const int id = read ? *p.ids.cbegin() : -1;
        QString passes = p.passes.join(u'+');
        bool confirmed = read && p.viewsRead.size() >= 2;
        for (const int view : {kRestoredHalfView, r.refocusedView}) {
            if (!read || confirmed || !p.viewsRead.contains(view))
                continue;
            if (const QString check = checkOnFrameRestored(ctx, r, p.quad, id, view);
                !check.isEmpty()) {
                confirmed = true;
                passes += u'+' + check;
            }
        }
        // A place a pass read on one image: labelled only where this confirms the same ID;
        // else its suggestion stands (and flags the frame).
        const auto suggested = std::find_if(
            book.pending.begin(), book.pending.end(), [&](const LabelBook::PendingSuggestion &s) {
                return !s.confirmed && overlapsAny(p.quad, {s.quad});
            });
        if (suggested != book.pending.end()) {
            if (confirmed && suggested->id == id) {
                book.addLabel(id, p.quad, LabelStatus::Auto, passes);
                book.labelled.push_back(p.quad);
                suggested->confirmed = true;
            }
            continue;
        }
        if (read) {
            book.addLabel(id, p.quad, confirmed ? LabelStatus::Auto : LabelStatus::Suggested,
                          passes);
            book.labelled.push_back(p.quad);
        } else if ((p.hinted || p.blurredHinted) && !book.decodedAt(p.quad)) {
            book.addHint(flag::RejectedCandidates, p.quad);
        }
    }
    book.addPendingSuggestions();
    book.result().rejectedCandidates = int(book.hintCount(flag::RejectedCandidates));
}

} // namespace markerlabel
