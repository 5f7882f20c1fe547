#pragma once

#include "domain/markerset.h"

#include <QJsonObject>
#include <QString>

#include <optional>

namespace markerlabel {

// How auto-annotation runs; stored in the project and echoed in reports.
struct DetectorConfig {
    MarkerSet markers;
    int minMarkerSide =
        20; // px; below it a read is kept only where its code fits the cells clearly
    double lowSharpness =
        60.0; // variance of the Laplacian at half size below which the robust passes run
    int borderMargin = 8; // px; a marker this close to the edge may be cut off
    // "robust": OpenCV's detector, then (only where something looks missed) half-size and
    // deblurred passes and soft decoding that must agree on two images; "default": OpenCV's
    // detector alone, with its 13 px thresholding window on the frame and the half image, a read
    // of the half image alone read again on the frame with the 23 px window (FrameDetector::Impl).
    QString passes = QStringLiteral("robust");

    QJsonObject toJson() const;
    static std::optional<DetectorConfig> fromJson(const QJsonObject &json,
                                                  QString *error = nullptr);
};

} // namespace markerlabel
