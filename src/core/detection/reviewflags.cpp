// The last stage: why a frame needs a person's look.

#include "detection/detectionstages.h"

#include <algorithm>

namespace markerlabel {

// A frame is flagged where there is evidence of a marker present and not labelled, or of an
// uncertain label. Blur alone is no such evidence: a blurred frame whose markers were all read
// is a hard example, the most valuable training image, and carries `blurred` only. A frame too
// blurred to read anything proves nothing either way, so it is flagged.
QStringList reviewReasons(const StageContext &ctx, const LabelBook &book)
{
    const QList<Label> &labels = book.result().labels;
    const bool suggestions = std::any_of(labels.cbegin(), labels.cend(), [](const Label &l) {
        return l.status == LabelStatus::Suggested;
    });
    const bool automatic = std::any_of(labels.cbegin(), labels.cend(), [](const Label &l) {
        return l.status == LabelStatus::Auto;
    });
    QStringList reasons;
    if (suggestions)
        reasons << QLatin1String(flag::UncertainMarker);
    if (book.result().rejectedCandidates > 0)
        reasons << QLatin1String(flag::RejectedCandidates);
    if (!automatic && book.frameBlurred() && ctx.on(rule::UnreadableBlur))
        reasons << QLatin1String(flag::UnreadableBlur);
    if (book.atBorder())
        reasons << QLatin1String(flag::MarkerAtBorder);
    for (const char *placed : {flag::MarkerCut, flag::MarkerCovered, flag::SmallMarker})
        if (book.hintCount(placed) > 0)
            reasons << QLatin1String(placed);
    if (!automatic && !reasons.isEmpty())
        reasons.prepend(QLatin1String(flag::NoMarkerFound));
    return reasons;
}

void setFlags(const StageContext &ctx, LabelBook &book)
{
    FrameDetection &result = book.result();
    const QStringList reasons = reviewReasons(ctx, book);
    if (!reasons.isEmpty())
        result.flags << QLatin1String(flag::NeedsReview) << reasons;
    if (book.blurred())
        result.flags << QLatin1String(flag::Blurred);
    if (!result.ignored.isEmpty())
        result.flags << QLatin1String(flag::IgnoredMarker);
}

} // namespace markerlabel
