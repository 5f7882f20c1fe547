#pragma once

#include "domain/types.h"

#include <QRectF>

#include <optional>

namespace markerlabel {

// One detection of a method on a frame: marker ID, axis-aligned box in image pixels, confidence
// (1 for OpenCV, which gives none). What the prediction cache stores and the sweep matches; a
// model's proposals (assist) also keep its corners.
struct Detection {
    int markerId = 0;
    QRectF box;
    double confidence = 1.0;
    std::optional<Corners> corners =
        std::nullopt; // a pose model's four keypoints or an OBB model's box
    friend bool operator==(const Detection &, const Detection &) = default;
};

} // namespace markerlabel
