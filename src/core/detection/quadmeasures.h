#pragma once

// Measures of a candidate square on an image, shared by the detector's stages. Internal to
// src/core.

#include "detection/arucoadapter.h"
#include "detection/codescorer.h"
#include "detection/detectionparams.h"
#include "domain/markerset.h"
#include "domain/types.h"

#include <opencv2/core.hpp>

#include <vector>

namespace markerlabel::quads {

double shortestSide(const aruco::Quad &q);
Corners toCorners(const aruco::Quad &q);
aruco::Quad scaled(const aruco::Quad &q, double factor);
// The domain's box IoU, on the quads' bounding boxes.
double boxIou(const aruco::Quad &a, const aruco::Quad &b);
bool overlapsAny(const aruco::Quad &q, const std::vector<aruco::Quad> &found);
// `bounds` grown by `pad` on every side, cut to an image of `size`.
cv::Rect grownInside(const cv::Rect &bounds, int pad, cv::Size size);

// How wide, in image pixels, the black-white edges of the quad's square are: a sharp marker's
// edges are one or two pixels, blur widens them.
double edgeWidth(const cv::Mat &gray, const aruco::Quad &q);
// Whether the quad's edges are blurred: wider than `blurredEdge` of its shortest side.
bool blurredEdges(const cv::Mat &gray, const aruco::Quad &q, double blurredEdge);

// Worth decoding at all: four corners, convex, the longest side at most three times the shortest
// (OpenCV's rejected squares may be foreshortened further than completed ones).
bool plausibleSquare(const aruco::Quad &q, double minSide);
// A rejected quad with a marker's layout once rectified: a dark border around a mix of dark and
// light cells.
bool isMarkerLike(const cv::Mat &gray, const aruco::Quad &q, const DetectionParams::Gate &gate);

// A soft read (CodeScorer): the best code fits the cells well, leads the best other ID of the
// whole dictionary and sits inside a dark border (DetectionParams::soft).
bool softRead(const aruco::CodeScore &s, const DetectionParams::SoftDecoding &p);
// The best fit of a code of the set, from CodeScorer's fit per ID (-2 if none).
double bestAllowedFit(const std::vector<double> &fitPerId, const MarkerSet &markers);

// Variance of the Laplacian of the half-size image.
double sharpnessOf(const cv::Mat &half);
// The frame's small grey thumbnail, for near-duplicate tests.
QByteArray signatureOf(const cv::Mat &half);

} // namespace markerlabel::quads
