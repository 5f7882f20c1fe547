#pragma once

#include "detection/detectionparams.h"
#include "domain/markerset.h"

#include <QJsonObject>
#include <QString>

#include <optional>

namespace markerlabel {

// How auto-annotation runs; stored in the project and echoed in reports.
struct DetectorConfig {
    MarkerSet markers;
    // "robust": OpenCV's detector, then (only where something looks missed) half-size and
    // deblurred passes and soft decoding that must agree on two images; "default": OpenCV's
    // detector alone, with its 13 px thresholding window on the frame and the half image, a read
    // of the half image alone read again on the frame with the 23 px window (FrameDetector::Impl).
    QString passes = QStringLiteral("robust");
    DetectionParams params;

    // The record: the marker set, the passes, the OpenCV version, kRuleSetVersion and every
    // parameter; `min_marker_side`, `low_sharpness` and `border_margin` repeat the three a person
    // sets in the window (report readers know them by those names).
    QJsonObject toJson() const;
    // A record without `params` (written before the parameters were recorded) takes the three
    // settings from the top level and the defaults for the rest.
    static std::optional<DetectorConfig> fromJson(const QJsonObject &json,
                                                  QString *error = nullptr);
};

} // namespace markerlabel
