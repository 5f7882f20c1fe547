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
// Where `square`, a cut square fitted to its visible edges in an image of `size`, has one side
// wholly past the border: the square with that side moved along the two sides running to the
// border, as deep as 0.75 to 1.35 times the side across from it. (The fit places the hidden side
// only roughly: it has no edge of its own to fit, and a cell edge inside pulls at it.) Empty
// where no side or more than one is hidden.
std::vector<aruco::Quad> depthGuesses(const aruco::Quad &square, cv::Size size);

} // namespace markerlabel::cutmarkers
