// The first stages: the frame's measures and OpenCV's read of it.

#include "detection/blurmeasure.h"
#include "detection/detectionstages.h"
#include "detection/quadmeasures.h"

#include <opencv2/imgproc.hpp>

namespace markerlabel {

using namespace quads;

FrameMeasures measureFrame(const cv::Mat &gray)
{
    FrameMeasures m;
    // Half size serves the sharpness score and the robust passes; downscaling shortens blur.
    if (gray.cols >= 4 && gray.rows >= 4)
        cv::resize(gray, m.half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    else
        m.half = gray;
    m.sharpness = sharpnessOf(m.half);
    m.signature = signatureOf(m.half);
    return m;
}

namespace {
// OpenCV's read of `id` on the frame around `quad`, with the window the frame was not read with.
std::optional<aruco::Quad> readOnFrameAround(const StageContext &ctx, const aruco::Quad &quad,
                                             int id)
{
    const cv::Rect bounds = cv::boundingRect(quad);
    // The light margin, and half the window beyond it (OpenCV also drops a square within 3 px
    // of the image's edge).
    const cv::Rect roi =
        grownInside(bounds, std::max(bounds.width, bounds.height) / 4 + 12, ctx.gray.size());
    if (roi.width < 16 || roi.height < 16)
        return std::nullopt;
    std::vector<aruco::Quad> found, rejected;
    std::vector<int> ids;
    ctx.parts.wideWindow.detect(ctx.gray(roi), found, ids, rejected);
    for (size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != id)
            continue;
        aruco::Quad read = found[i];
        for (cv::Point2f &p : read)
            p += cv::Point2f(float(roi.x), float(roi.y));
        if (boxIou(read, quad) >= ctx.params.plain.samePlaceIou)
            return read;
    }
    return std::nullopt;
}

// OpenCV on the frame with its 13 px window, and on the half image with the same window, which
// there sees what a 26 px one sees on the frame: together they read what the 13 and 23 px
// windows read on the frame, and more, in 0.7 of the time. A marker read at half size only is
// read again on the frame around it with the 23 px window, and that read, at the frame's
// resolution, is the label; where that fails, the half image's read is a weak pass's read.
void readFrame(const StageContext &ctx, const cv::Mat &half, PlainReads &out, std::vector<int> &ids,
               std::vector<Candidate> &halfOnly)
{
    const int smallest = ctx.params.gate.smallestReadable;
    // Too small to halve (or the half image's read switched off): OpenCV's two windows.
    if (std::min(half.cols, half.rows) < 2 * smallest || !ctx.on(rule::HalfRead)) {
        ctx.parts.plain.detect(ctx.gray, out.quads, ids, out.rejected);
        return;
    }
    ctx.parts.narrowWindow.detect(ctx.gray, out.quads, ids, out.rejected);
    std::vector<aruco::Quad> halfQuads, halfRejected;
    std::vector<int> halfIds;
    ctx.parts.narrowWindow.detect(half, halfQuads, halfIds, halfRejected);
    const std::vector<aruco::Quad> frameQuads = out.quads;
    for (size_t i = 0; i < halfIds.size(); ++i) {
        const aruco::Quad quad = scaled(halfQuads[i], 2.0);
        if (overlapsAny(quad, frameQuads))
            continue;
        if (const std::optional<aruco::Quad> read = readOnFrameAround(ctx, quad, halfIds[i])) {
            out.quads.push_back(*read);
            ids.push_back(halfIds[i]);
        } else {
            halfOnly.push_back({halfIds[i], quad, QStringLiteral("half"), false, kHalfView});
        }
    }
    // The 23 px window's unread squares, which the frame no longer gives, from the half image.
    for (const aruco::Quad &q : halfRejected)
        out.rejected.push_back(scaled(q, 2.0));
}
} // namespace

PlainReads readPlain(const StageContext &ctx, const FrameMeasures &measures, bool robust)
{
    PlainReads out;
    std::vector<int> ids;
    std::vector<Candidate> halfOnly;
    readFrame(ctx, measures.half, out, ids, halfOnly);
    // Blur: where OpenCV read markers, their own edges tell (cheap, and about the markers, not
    // the background); where it read none, the whole frame's directional blur. Only markers of
    // the set count: a foreign marker says nothing about the frame's labels.
    bool plainBlurred = false, anyAllowed = false;
    std::vector<bool> blurredRead(ids.size(), false);
    for (size_t i = 0; i < ids.size(); ++i)
        if (ctx.markers().allows(ids[i])) {
            anyAllowed = true;
            blurredRead[i] = blurredEdges(ctx.gray, out.quads[i], ctx.params.plain.blurredEdge);
            plainBlurred |= blurredRead[i];
        }
    out.readSharp = anyAllowed && !plainBlurred;
    out.frameBlurred = anyAllowed
                           ? plainBlurred
                           : blurmeasure::blurredFrame(measures.half, ctx.params.gate.blurredFrame);
    for (size_t i = 0; i < ids.size(); ++i)
        out.candidates.push_back(
            {ids[i], out.quads[i], QStringLiteral("default"), true, kFullView, blurredRead[i]});
    out.candidates.insert(out.candidates.end(), halfOnly.begin(), halfOnly.end());
    if (robust) // (what decides whether the robust passes run)
        for (const aruco::Quad &q : out.rejected)
            if (isMarkerLike(ctx.gray, q, ctx.params.gate) && !overlapsAny(q, out.quads))
                ++out.markerLike;
    return out;
}

bool robustPassesWanted(const StageContext &ctx, const FrameMeasures &m, const PlainReads &plain)
{
    return plain.quads.empty() || plain.markerLike > 0 ||
           m.sharpness < ctx.params.gate.lowSharpness || plain.frameBlurred;
}

} // namespace markerlabel
