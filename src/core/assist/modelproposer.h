#pragma once

#include "detection/detectorconfig.h"
#include "domain/detection.h"
#include "domain/records.h"
#include "domain/types.h"

#include <QHash>
#include <QList>
#include <QString>
#include <QStringList>

#include <memory>

namespace cv {
class Mat;
}

namespace markerlabel {

class FrameDetector;

struct ProposalOptions {
    double confidence = 0.5;   // model detections below it are ignored
    bool verifiedOnly = false; // propose only what the detector confirmed (flags still set)
    QString modelName;         // shown with each proposal
    QString modelSha256;       // and kept with it: the model by content
};

// Turns a model's detections (marker IDs already mapped from its classes) into suggestions for
// a person, checked against the project's own detector inside each box: the same ID read there
// gives the exact corners (verified); another whitelisted ID gives that ID (corrected, and the
// frame is flagged model_disagrees); nothing read keeps the model's geometry (unverified). A
// detection that an existing label (or a rejected one) already covers proposes nothing; one
// covered by a label of another ID flags model_disagrees. A box around a marker the detector reads
// as an ID outside the set (a foreign marker) proposes and flags nothing. Thread-safe: propose()
// may run on many threads at once.
class ModelProposer
{
public:
    static std::unique_ptr<ModelProposer> create(const DetectorConfig &project, QString *error);
    ~ModelProposer();

    FrameProposals propose(qint64 frameId, const QString &imagePath, const QList<Label> &existing,
                           const QList<Detection> &detections,
                           const ProposalOptions &options) const;

    // The overlap from which a model box is the same marker as a label.
    static constexpr double kSamePlaceIou = 0.3;

private:
    ModelProposer() = default;
    struct Check {
        ModelCheck check = ModelCheck::Unverified;
        int markerId = 0;
        Corners corners{};
        QString pass;
        bool foreign = false; // the box holds a marker the detector read as outside the set
    };
    Check verify(const cv::Mat &gray, const Detection &d) const;

    DetectorConfig m_config;
    std::unique_ptr<FrameDetector> m_whitelist;          // the project's detector
    QHash<int, std::shared_ptr<FrameDetector>> m_single; // one ID each: soft decoding of blur
};

} // namespace markerlabel
