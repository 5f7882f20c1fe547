#include "detection/markersnap.h"

namespace markerlabel::MarkerSnap {

std::optional<Corners> find(const DetectorConfig &project, const QString &imagePath,
                            const QRectF &region, int markerId, QString *error)
{
    DetectorConfig config = project;
    config.markers = MarkerSet::fromIds(project.markers.dictionary(), {markerId});
    config.passes = QStringLiteral("robust");
    config.params.plain.minMarkerSide =
        std::min(config.params.plain.minMarkerSide, 10); // the person says a marker is here
    const std::unique_ptr<FrameDetector> detector = FrameDetector::create(config, error);
    if (!detector)
        return std::nullopt;
    const FrameDetection found = detector->detectRegion(imagePath, region);
    if (!found.error.isEmpty()) {
        if (error)
            *error = found.error;
        return std::nullopt;
    }
    // The read that overlaps the drawn region most; one whose centre lies outside it is another
    // marker.
    std::optional<Corners> best;
    double bestOverlap = 0;
    for (const Label &l : found.labels) {
        if (l.markerId != markerId || l.status == LabelStatus::Rejected)
            continue;
        const QRectF box = boundingBox(l.corners);
        if (!region.contains(box.center()))
            continue;
        const QRectF common = box.intersected(region);
        const double overlap =
            common.width() * common.height() / std::max(1.0, box.width() * box.height());
        if (overlap > bestOverlap) {
            bestOverlap = overlap;
            best = l.corners;
        }
    }
    return best;
}

} // namespace markerlabel::MarkerSnap
