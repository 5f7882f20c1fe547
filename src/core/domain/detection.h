#pragma once

#include <QRectF>

namespace markerlabel {

// One detection of a method on a frame: marker ID, axis-aligned box in image pixels, confidence
// (1 for OpenCV, which gives none). What the prediction cache stores and the sweep matches.
struct Detection {
    int markerId = 0;
    QRectF box;
    double confidence = 1.0;
    friend bool operator==(const Detection &, const Detection &) = default;
};

} // namespace markerlabel
