#include "assist/modelproposer.h"

#include "detection/framedetector.h"
#include "media/cvimage.h"

#include <algorithm>

namespace markerlabel {

namespace {
Corners boxCorners(const QRectF &box)
{
    return {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
}

// The detector's read inside a model box: the one overlapping it most, if its centre lies in
// the box (one whose centre lies outside is a neighbouring marker).
const Label *bestReadIn(const FrameDetection &found, const QRectF &box)
{
    const Label *best = nullptr;
    double bestIou = 0;
    for (const Label &l : found.labels) {
        if (l.status == LabelStatus::Rejected)
            continue;
        const QRectF read = boundingBox(l.corners);
        const double overlap = iou(read, box);
        if (box.contains(read.center()) && overlap > bestIou) {
            bestIou = overlap;
            best = &l;
        }
    }
    return best;
}

// A marker outside the set read inside the box: its centre lies in it, as for bestReadIn.
bool foreignReadIn(const FrameDetection &found, const QRectF &box)
{
    return std::any_of(
        found.ignored.cbegin(), found.ignored.cend(),
        [&box](const IgnoredMarker &m) { return box.contains(boundingBox(m.corners).center()); });
}
} // namespace

std::unique_ptr<ModelProposer> ModelProposer::create(const DetectorConfig &project, QString *error)
{
    std::unique_ptr<ModelProposer> proposer(new ModelProposer);
    proposer->m_config = project;
    DetectorConfig whitelist = project;
    whitelist.passes = QStringLiteral("robust");
    proposer->m_whitelist = FrameDetector::create(whitelist, error);
    if (!proposer->m_whitelist)
        return nullptr;
    for (int id : project.markers.whitelist()) {
        DetectorConfig single = whitelist;
        single.markers = MarkerSet::fromIds(project.markers.dictionary(), {id});
        single.params.plain.minMarkerSide =
            std::min(single.params.plain.minMarkerSide, 10); // the model says one is here
        std::shared_ptr<FrameDetector> detector = FrameDetector::create(single, error);
        if (!detector)
            return nullptr;
        proposer->m_single.insert(id, std::move(detector));
    }
    return proposer;
}

ModelProposer::~ModelProposer() = default;

ModelProposer::Check ModelProposer::verify(const cv::Mat &gray, const Detection &d) const
{
    Check result;
    result.markerId = d.markerId;
    result.corners = d.corners.value_or(boxCorners(d.box));
    // First whatever the project reads there with its whole whitelist: a different ID is a
    // disagreement the person should see.
    const FrameDetection found = m_whitelist->detectRegion(gray, d.box);
    if (const Label *read = bestReadIn(found, d.box)) {
        result.check = read->markerId == d.markerId ? ModelCheck::Verified : ModelCheck::Corrected;
        result.markerId = read->markerId;
        result.corners = read->corners;
        result.pass = read->pass;
        return result;
    }
    // A foreign marker looks like ours to a model that cannot read its cells; the detector can.
    if (foreignReadIn(found, d.box)) {
        result.foreign = true;
        return result;
    }
    // Then the one ID the model names: whitelist-constrained soft decoding reads blur that a
    // whole-dictionary read cannot.
    if (const auto single = m_single.value(d.markerId)) {
        const FrameDetection one = single->detectRegion(gray, d.box);
        if (const Label *read = bestReadIn(one, d.box); read && read->markerId == d.markerId) {
            result.check = ModelCheck::Verified;
            result.corners = read->corners;
            result.pass = read->pass;
        }
    }
    return result;
}

FrameProposals ModelProposer::propose(qint64 frameId, const QString &imagePath,
                                      const QList<Label> &existing,
                                      const QList<Detection> &detections,
                                      const ProposalOptions &options) const
{
    FrameProposals out;
    out.frameId = frameId;
    QList<Label> covering; // what a model box may not be proposed over
    for (const Label &l : existing) {
        if (l.source == LabelSource::Model && l.status == LabelStatus::Suggested)
            out.stale << l.id; // replaced by this run's proposals
        else
            covering << l;
    }
    QList<Detection> sorted;
    for (const Detection &d : detections)
        if (d.confidence >= options.confidence)
            sorted << d;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Detection &a, const Detection &b) {
        return a.confidence > b.confidence;
    });
    auto addFlag = [&out](const char *name) {
        if (!out.flags.contains(QLatin1String(name)))
            out.flags << QLatin1String(name);
    };
    cv::Mat gray; // decoded once, and only when something needs checking
    QList<QRectF> proposedBoxes;
    for (const Detection &d : sorted) {
        const auto same = [&d](const QRectF &box) { return iou(box, d.box) >= kSamePlaceIou; };
        const auto cover = std::find_if(covering.cbegin(), covering.cend(),
                                        [&](const Label &l) { return same(l.box); });
        if (cover != covering.cend()) {
            if (cover->markerId != d.markerId && cover->status != LabelStatus::Rejected)
                addFlag(flag::ModelDisagrees);
            continue;
        }
        if (std::any_of(proposedBoxes.cbegin(), proposedBoxes.cend(), same))
            continue; // a second class at the same place: the more confident one stands
        proposedBoxes << d.box;
        if (gray.empty()) {
            DecodedImage decoded = decodeImage(imagePath, true);
            if (decoded.pixels.empty()) {
                out.error = QStringLiteral("%1: %2").arg(imagePath, decoded.error);
                out.suggestions.clear();
                out.flags.clear();
                out.stale.clear();
                return out;
            }
            gray = decoded.pixels;
        }
        const Check check = verify(gray, d);
        if (check.foreign)
            continue;
        // A loose box around a marker that is labelled already: the read is that label.
        const QRectF read = boundingBox(check.corners);
        const auto known = std::find_if(covering.cbegin(), covering.cend(), [&](const Label &l) {
            return check.check != ModelCheck::Unverified && iou(l.box, read) >= 0.5;
        });
        if (known != covering.cend()) {
            if (known->markerId != d.markerId && known->status != LabelStatus::Rejected)
                addFlag(flag::ModelDisagrees);
            continue;
        }
        addFlag(flag::ModelSeesMarker);
        if (check.check == ModelCheck::Corrected)
            addFlag(flag::ModelDisagrees);
        if (options.verifiedOnly && check.check == ModelCheck::Unverified)
            continue;
        Label s;
        s.frameId = frameId;
        s.markerId = check.markerId;
        s.classIndex = m_config.markers.classFor(check.markerId).value_or(MarkerClass{}).classIndex;
        s.corners = check.corners;
        s.box = boundingBox(s.corners);
        s.source = LabelSource::Model;
        s.status = LabelStatus::Suggested;
        s.pass = check.pass;
        s.model = options.modelName;
        s.modelSha256 = options.modelSha256;
        s.confidence = d.confidence;
        s.check = check.check;
        out.suggestions << s;
        (check.check == ModelCheck::Verified    ? out.verified
         : check.check == ModelCheck::Corrected ? out.corrected
                                                : out.unverified) += 1;
    }
    // Verified first: the person meets the sure ones before the guesses.
    std::stable_sort(
        out.suggestions.begin(), out.suggestions.end(), [](const Label &a, const Label &b) {
            return (a.check == ModelCheck::Unverified) < (b.check == ModelCheck::Unverified);
        });
    return out;
}

} // namespace markerlabel
