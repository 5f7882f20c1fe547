#pragma once

// Squares cut by the image border, which OpenCV's detector drops before decoding (a candidate
// must keep a distance to the border). Internal to src/core.

#include "detection/arucoadapter.h"

#include <vector>

namespace markerlabel::cutmarkers {

// Dark convex regions touching the image border whose visible corners give a square: each
// returned as the whole square, extended past the border where it is cut, in `gray`'s pixel
// coordinates. `minSide`: the shortest visible side kept.
std::vector<aruco::Quad> findCutSquares(const cv::Mat &gray, double minSide);
// The same among `outlines` (quadrefine::darkOutlines) of an image of `size`.
std::vector<aruco::Quad> findCutSquares(const std::vector<std::vector<cv::Point>> &outlines,
                                        cv::Size size, double minSide);

} // namespace markerlabel::cutmarkers
