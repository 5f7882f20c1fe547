// Evidence of markers OpenCV cannot see: cut by the image border, or with a corner covered.
// They flag the frame (a hint where to look); they never make a label.

#include "detection/cutmarkers.h"
#include "detection/detectionstages.h"
#include "detection/quadmeasures.h"
#include "detection/quadrefine.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <limits>

namespace markerlabel {

using namespace quads;

namespace {
// Whether a square on an image reads as a marker, with at least a ring separation and a lead of
// the best code over the others (CodeScore::ringSeparation, ::margin).
using Looks = bool (*)(const StageContext &, const LabelBook &, const cv::Mat &,
                       const aruco::Quad &, double, double);

// Few cells of a cut square are visible, so several codes may fit alike: enough that a
// whitelisted code is among the best, on a square with a dark frame and a light margin; or,
// with a clearly dark frame, that some code fits the visible cells well (a cut marker of any ID
// is worth a look, to label or exclude); or, on a blurred frame, a strong outline around light
// and dark cells; or, on any frame, a clearly printed frame around light and dark cells whatever
// code they fit. Either way on the marker's edge (its outline's contrast), with every visible
// border cell darker than every visible margin cell: textures of real photos fit some code too,
// but rarely with two clean levels and a sharp outline.
bool looksCut(const StageContext &ctx, const LabelBook &book, const cv::Mat &image,
              const aruco::Quad &square, double ringSeparation, double minMargin)
{
    const DetectionParams::CutMarkers &p = ctx.params.cut;
    const DetectionParams::SoftDecoding &soft = ctx.params.soft;
    const double edgeContrast = quadrefine::edgeContrast(image, square);
    if (edgeContrast < p.edgeContrast)
        return false; // the cheap test first: most squares off a marker's edge end here
    std::vector<double> fits;
    // The codes are compared only past the rules' border and ring tests below; where the whole
    // code is inside, its rule has no ring test and the square is scored again without it.
    aruco::CodeScore read = ctx.parts.scorer.score(image, square, &fits,
                                                   std::min(soft.border, p.border), ringSeparation);
    const int allBits = ctx.parts.scorer.bitsPerMarker();
    if (read.id < 0 && read.visibleBits == allBits)
        read = ctx.parts.scorer.score(image, square, &fits, soft.border);
    // Only the black frame cut off (OpenCV keeps its squares off the border): the whole code is
    // inside and must read clearly as one of the set; with all codes allowed, squares on texture
    // at the border read as some code.
    if (read.visibleBits == allBits)
        return ctx.constrained && softRead(read, soft) && ctx.markers().allows(read.id);
    if (book.blurred() && ctx.on(rule::CutBlurred) && edgeContrast >= p.blurredEdgeContrast &&
        read.visibleBits >= p.visibleBits && read.borderDark >= p.blurredBorder &&
        read.ringSeparation >= 0 && read.innerSpread >= p.blurredInnerSpread)
        return true;
    if (ctx.on(rule::CutClearFrame) && read.visibleBits >= p.visibleBits &&
        edgeContrast >= p.clearFrameEdgeContrast && read.borderDark >= p.clearFrameBorder &&
        read.ringSeparation >= p.clearFrameRingSeparation && read.innerSpread >= p.innerSpread)
        return true;
    if (read.visibleBits < p.visibleBits || read.fit < p.fit ||
        read.ringSeparation < ringSeparation || read.innerSpread < p.innerSpread ||
        read.margin < minMargin)
        return false;
    const double whitelistedFit = bestAllowedFit(fits, ctx.markers());
    return (whitelistedFit >= read.fit - p.whitelistedLead && read.borderDark >= p.border) ||
           read.borderDark >= p.clearBorder;
}

// What may cover corner `k` of `square`, with the margin past the corner; the border cells it
// cuts into count as covered.
std::vector<cv::Point2f> cornerCover(const aruco::Quad &square, int k,
                                     const DetectionParams::CoveredMarkers &p)
{
    const cv::Point2f a = square[size_t(k)], b = square[size_t((k + 1) % 4)],
                      d = square[size_t((k + 3) % 4)];
    const cv::Point2f centre = (square[0] + square[1] + square[2] + square[3]) * 0.25f;
    const float along = float(p.coverAlongSides), inwards = float(p.coverToCentre),
                past = float(p.coverPastCorner);
    return {a + (b - a) * along, a + (centre - a) * inwards, a + (d - a) * along,
            a + (a - centre) * past};
}

// A square with a corner covered, on its marker's edge, whose cells outside one of its corners
// read as a cut marker's visible ones, and more strictly: the best code is a whitelisted one
// with a lead over the others (most cells are visible, so the codes separate; squares of texture
// and printed shapes with a corner hidden fit some code of the dictionary as well as a marker
// does).
bool looksCovered(const StageContext &ctx, const LabelBook &, const cv::Mat &image,
                  const aruco::Quad &square, double ringSeparation, double minMargin)
{
    const DetectionParams::CutMarkers &p = ctx.params.cut;
    if (quadrefine::edgeContrast(image, square) < p.edgeContrast)
        return false;
    std::vector<std::vector<cv::Point2f>> covers;
    for (int k = 0; k < 4; ++k)
        covers.push_back(cornerCover(square, k, ctx.params.covered));
    // Below the border's darkness or the rings' separation the codes are not compared at all
    // (the ID stays -1): most squares end there.
    for (const aruco::CodeScore &read :
         ctx.parts.scorer.scoreEachHidden(image, square, covers, p.border, ringSeparation))
        if (read.id >= 0 && ctx.markers().allows(read.id) && read.fit >= p.fit &&
            read.margin >= minMargin && read.innerSpread >= p.innerSpread)
            return true;
    return false;
}

// The first of `roughSquares` on the restored half image that, fitted there from an outline
// contrast of `minRoughContrast` up, `looks` like a marker (with the restored image's ring
// separation and `minMargin`) is hinted for `reason`.
void hintFittedOnRestored(const StageContext &ctx, const cv::Mat &restored,
                          const std::vector<aruco::Quad> &roughSquares, const char *reason,
                          Looks looks, double minMargin, double minRoughContrast, LabelBook &book)
{
    for (const aruco::Quad &rough : roughSquares) {
        if (book.labelledAt(scaled(rough, 2.0)) ||
            quadrefine::edgeContrast(restored, rough) < minRoughContrast)
            continue; // the fit is the costly part; restored textures give many rough squares
        const aruco::Quad fitted = quadrefine::refine(restored, rough);
        if (looks(ctx, book, restored, fitted, ctx.params.cut.restoredRingSeparation, minMargin)) {
            book.addHint(reason, scaled(fitted, 2.0));
            return;
        }
    }
}

// Whether a cut square found on the frame (`found`), fitted there, looks cut at one of a few
// sizes or, where its fitted square shows a marker's dark frame, at one of a few depths across
// the cut; the square that does.
std::optional<aruco::Quad> cutSquareOnFrame(const StageContext &ctx, const LabelBook &book,
                                            const aruco::Quad &found)
{
    const DetectionParams::CutMarkers &p = ctx.params.cut;
    const aruco::Quad fitted = quadrefine::refine(ctx.gray, found);
    const cv::Point2f centre = (fitted[0] + fitted[1] + fitted[2] + fitted[3]) * 0.25f;
    for (const float grow : {1.0f, float(1 - p.sizeStep), float(1 + p.sizeStep)}) {
        aruco::Quad square = fitted;
        for (cv::Point2f &pt : square)
            pt = centre + (pt - centre) * grow;
        if (looksCut(ctx, book, ctx.gray, square, p.ringSeparation, 0))
            return square;
    }
    // The depths only where the fitted square shows a marker's dark frame on an edge (its
    // border measured without comparing codes). A depth is one more freedom to fit some code:
    // deep ones leave few cells inside, which several codes fit alike, so a guess must also read
    // as one code clearly before the others.
    if (!ctx.on(rule::CutDepths))
        return std::nullopt;
    const std::vector<aruco::Quad> deeper = cutmarkers::depthGuesses(fitted, ctx.gray.size());
    if (deeper.empty() || quadrefine::edgeContrast(ctx.gray, fitted) < p.edgeContrast ||
        ctx.parts.scorer.score(ctx.gray, fitted, nullptr, std::numeric_limits<double>::infinity())
                .borderDark < p.border)
        return std::nullopt;
    for (const aruco::Quad &square : deeper)
        if (looksCut(ctx, book, ctx.gray, square, p.ringSeparation, ctx.params.soft.hintMargin))
            return square;
    return std::nullopt;
}

// A grey cover is dark next to the light margin, so where it reaches past the margin the
// marker's outline runs on into the scene's and no square is left to complete. Only clearly dark
// pixels, the black frame and cells but not the cover, part them again.
void findCoveredOnClearlyDark(const StageContext &ctx, const FrameMeasures &m,
                              const Restorations &r, const Outlines &o, LabelBook &book)
{
    const DetectionParams::CoveredMarkers &p = ctx.params.covered;
    const double smallest = ctx.params.gate.smallestReadable / 2.0;
    // Completed clipped squares and the least-area rectangles around the clearly dark regions of
    // `image`: with the cover cut away, a marker's dark region is often the square less a notch
    // too shallow for the clipped-square search, which the rectangle still follows.
    const auto roughSquares = [&](const cv::Mat &image, const cv::Mat &mean) {
        const auto outlines = quadrefine::darkOutlines(image, mean, p.clearlyDarkBy);
        std::vector<aruco::Quad> rough =
            quadrefine::findClippedSquares(outlines, image.size(), smallest);
        for (aruco::Quad &q : quadrefine::darkRectangles(outlines, image.size(), smallest))
            rough.push_back(std::move(q));
        return rough;
    };
    for (const aruco::Quad &q : roughSquares(m.half, o.halfMean)) {
        const aruco::Quad rough = scaled(q, 2.0);
        if (book.labelledAt(rough) ||
            quadrefine::edgeContrast(ctx.gray, rough) < p.clearlyDarkRoughContrast)
            continue;
        const aruco::Quad square = quadrefine::refine(ctx.gray, rough);
        if (!book.labelledAt(square) &&
            looksCovered(ctx, book, ctx.gray, square, ctx.params.cut.ringSeparation,
                         ctx.params.soft.hintMargin)) {
            book.addHint(flag::MarkerCovered, square);
            return;
        }
    }
    if (!r.restored.empty())
        hintFittedOnRestored(ctx, r.restored, roughSquares(r.restored, o.restoredMean),
                             flag::MarkerCovered, &looksCovered, ctx.params.soft.hintMargin,
                             p.clearlyDarkRestoredRoughContrast, book);
}
} // namespace

void findCutMarker(const StageContext &ctx, const FrameMeasures &m, const Restorations &r,
                   const Outlines &o, LabelBook &book)
{
    if (!ctx.on(rule::CutMarkers))
        return;
    const DetectionParams::CutMarkers &p = ctx.params.cut;
    const double smallest = ctx.params.gate.smallestReadable / 2.0;
    cv::Mat quarter = r.quarter;
    if (quarter.empty())
        cv::resize(m.half, quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    // At half size, and at quarter size for large markers (their black cells are wider than
    // the thresholding window at half size, which leaves them hollow).
    std::vector<aruco::Quad> cutSquares;
    for (const aruco::Quad &q : cutmarkers::findCutSquares(o.half, m.half.size(), smallest))
        cutSquares.push_back(scaled(q, 2.0));
    for (const aruco::Quad &q : cutmarkers::findCutSquares(quarter, smallest))
        cutSquares.push_back(scaled(q, 4.0));
    for (const aruco::Quad &found : cutSquares) {
        if (book.labelledAt(found) ||
            quadrefine::edgeContrast(ctx.gray, found) < p.roughFullContrast)
            continue; // the fit is the costly part
        if (const std::optional<aruco::Quad> square = cutSquareOnFrame(ctx, book, found)) {
            book.addHint(flag::MarkerCut, *square);
            return;
        }
    }
    // Where motion blur was undone, the restored half image as well, fitted and read there: a
    // streaked cut marker shows its outline and cells only once restored.
    if (!r.restored.empty())
        hintFittedOnRestored(ctx, r.restored,
                             cutmarkers::findCutSquares(o.restored, r.restored.size(), smallest),
                             flag::MarkerCut, &looksCut, 0, p.roughContrast, book);
}

void findCoveredMarker(const StageContext &ctx, const FrameMeasures &m, const Restorations &r,
                       const Outlines &o, const UnreadSquares &unread, LabelBook &book)
{
    // Only where nothing else flags the frame: the flag is what this adds, and a person looking
    // at a flagged frame sees the covered marker too.
    if (!ctx.on(rule::CoveredMarkers) || !reviewReasons(ctx, book).isEmpty())
        return;
    const double ringSeparation = ctx.params.cut.ringSeparation;
    const double minMargin = ctx.params.soft.hintMargin;
    for (const aruco::Quad &square : unread.clipped)
        if (!book.labelledAt(square) &&
            looksCovered(ctx, book, ctx.gray, square, ringSeparation, minMargin)) {
            book.addHint(flag::MarkerCovered, square);
            return;
        }
    // Where motion blur was undone, the restored half image's squares as well: a streaked
    // marker's outline and cells show only once restored.
    if (!r.restored.empty())
        hintFittedOnRestored(ctx, r.restored,
                             quadrefine::findClippedSquares(o.restored, r.restored.size(),
                                                            ctx.params.gate.smallestReadable / 2.0),
                             flag::MarkerCovered, &looksCovered, minMargin,
                             ctx.params.cut.roughContrast, book);
    if (!book.hintCount(flag::MarkerCovered) && ctx.constrained && ctx.on(rule::CoveredClearlyDark))
        findCoveredOnClearlyDark(ctx, m, r, o, book);
}

} // namespace markerlabel
