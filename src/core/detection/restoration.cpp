// The robust passes' images: the half image, the streak undone at half and quarter size, and
// defocus undone, each read by OpenCV.

#include "detection/detectionstages.h"
#include "detection/quadmeasures.h"
#include "media/blur.h"

#include <opencv2/imgproc.hpp>

namespace markerlabel {

using namespace quads;

namespace {
void runPass(const aruco::Detector &detector, const cv::Mat &image, double scale,
             const QString &name, int view, Restorations &r)
{
    std::vector<aruco::Quad> c, rejected;
    std::vector<int> found;
    try {
        detector.detect(image, c, found, rejected);
    } catch (const cv::Exception &) {
        return;
    }
    for (size_t i = 0; i < found.size(); ++i)
        r.candidates.push_back({found[i], scaled(c[i], 1.0 / scale), name, false, view});
    for (const aruco::Quad &q : rejected)
        r.rejected.push_back(scaled(q, 1.0 / scale));
}

// Motion blur longer than a cell defeats thresholding at any scale; undo it instead: the streak
// estimated from the cepstrum, removed by Wiener deconvolution at half and at quarter size. The
// two restorations differ in sampling, noise and ringing, so a marker both read is no artefact of
// one of them. (The lengths a little under the estimate read best: the cepstrum's peak sits
// about a pixel beyond the streak.)
void restoreStreak(const StageContext &ctx, const FrameMeasures &m, bool frameBlurred,
                   Restorations &r)
{
    const DetectionParams::Restoration &p = ctx.params.restoration;
    const std::optional<deblur::MotionEstimate> motion =
        deblur::estimateMotion(m.half, p.shortestStreak, p.longestStreak);
    if (!motion)
        return;
    r.motion = motion;
    const cv::Mat streak =
        blur::motionKernel(std::max(1.0, motion->length - p.streakOvershoot), motion->angleDegrees);
    // Defocus blurs every direction alike: the streak's deconvolution leaves it, a disc's undoes
    // it (the cepstrum's ring sits at about the disc's diameter).
    const bool defocused =
        motion->isotropy >= p.defocusIsotropy && frameBlurred && ctx.on(rule::Refocus);
    const cv::Mat disc =
        defocused ? blur::defocusKernel(p.defocusRadiusPerLength * motion->length) : cv::Mat();
    const deblur::WienerRestorer halfRestorer(
        m.half, std::max({streak.cols, streak.rows, disc.cols, disc.rows}));
    r.restored = halfRestorer.deconvolve(streak, p.noiseToSignal);
    r.views.push_back({r.restored, 0.5, "soft_deblurred_half"});
    runPass(ctx.parts.narrowWindow, r.restored, 0.5, QStringLiteral("deblurred_half"),
            kRestoredHalfView, r);
    cv::resize(m.half, r.quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    if (ctx.on(rule::QuarterRestoration)) {
        r.restoredQuarter = deblur::wienerDeconvolve(
            r.quarter,
            blur::motionKernel(std::max(1.0, motion->length / 2 - p.quarterOvershoot),
                               motion->angleDegrees),
            p.noiseToSignal);
        r.views.push_back({r.restoredQuarter, 0.25, "soft_deblurred_quarter"});
        runPass(ctx.parts.narrowWindow, r.restoredQuarter, 0.25,
                QStringLiteral("deblurred_quarter"), kRestoredQuarterView, r);
    }
    if (defocused) {
        r.refocused = halfRestorer.deconvolve(disc, p.noiseToSignal);
        r.refocusedView = int(r.views.size());
        r.views.push_back({r.refocused, 0.5, "soft_refocused_half"});
        runPass(ctx.parts.narrowWindow, r.refocused, 0.5, QStringLiteral("refocused_half"),
                r.refocusedView, r);
    }
}
} // namespace

Restorations restore(const StageContext &ctx, const FrameMeasures &m, const PlainReads &plain,
                     bool run)
{
    Restorations r;
    r.views = {{ctx.gray, 1.0, "soft_full"}};
    if (!run)
        return r;
    // The plain pass read the half image with the 13 px window; its reads there are candidates
    // already.
    r.views.push_back({m.half, 0.5, "soft_half"});
    // A frame whose reads are sharp, and sharp as a whole, has no blur to undo: its restorations
    // only ring its textures into squares. Where nothing was read the whole frame's measures may
    // miss a blurred marker on a plain scene, so such a frame is restored unless nothing in it
    // looks like a marker either.
    const bool nothingToRead = plain.quads.empty() && plain.markerLike == 0 && !plain.frameBlurred;
    if (((plain.readSharp || nothingToRead) && m.sharpness >= ctx.params.gate.lowSharpness) ||
        !ctx.on(rule::Restoration))
        return r;
    try { // a failed restoration costs its passes, never the frame's other labels
        restoreStreak(ctx, m, plain.frameBlurred, r);
    } catch (const cv::Exception &) {
    }
    return r;
}

// The frame itself restored at full size around the marker only (restoring the whole frame
// would cost four half images): other sampling, other noise and ringing, so a second image,
// whose cells must soft-read as `id` clearly.
QString checkOnFrameRestored(const StageContext &ctx, const Restorations &r,
                             const aruco::Quad &quad, int id, int view)
{
    if (!r.motion || (view != kRestoredHalfView && view != r.refocusedView) ||
        !ctx.on(rule::FrameRestoredCheck))
        return {};
    const DetectionParams::Restoration &p = ctx.params.restoration;
    // The half image's kernel at twice the size: the streak less the cepstrum's overshoot, or
    // the disc.
    const bool streak = view == kRestoredHalfView;
    const double length = std::max(1.0, 2 * r.motion->length - 2 * p.streakOvershoot);
    const cv::Mat kernel =
        streak ? blur::motionKernel(length, r.motion->angleDegrees)
               : blur::defocusKernel(2 * p.defocusRadiusPerLength * r.motion->length);
    const double reach = 2 * (streak ? length : kernel.cols); // twice the kernel, for ringing
    const cv::Rect bounds = cv::boundingRect(quad);
    const cv::Rect roi = grownInside(
        bounds, int(std::max(0.5 * std::max(bounds.width, bounds.height), reach)), ctx.gray.size());
    if (roi.width < 16 || roi.height < 16)
        return {};
    const cv::Mat restored = deblur::wienerDeconvolve(ctx.gray(roi), kernel, p.noiseToSignal);
    aruco::Quad local = quad;
    for (cv::Point2f &pt : local)
        pt -= cv::Point2f(float(roi.x), float(roi.y));
    const aruco::CodeScore check = ctx.parts.scorer.score(restored, local);
    if (!softRead(check, ctx.params.soft) || check.id != id)
        return {};
    return streak ? QStringLiteral("soft_deblurred_full") : QStringLiteral("soft_refocused_full");
}

} // namespace markerlabel
