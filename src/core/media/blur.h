#pragma once

// Blur kernels shared by the demo generator and blur synthesis. Internal to src/core.

#include <opencv2/core.hpp>

namespace markerlabel::blur {

// The kernels themselves, normalised to sum 1: a line of `length` pixels at `angleDegrees`
// (anti-aliased), and a uniform disc. Deblurring inverts the same kernels.
cv::Mat motionKernel(double length, double angleDegrees);
cv::Mat defocusKernel(double radius);

// Linear motion blur of `length` pixels at `angleDegrees`, in place; any depth and channels.
void motion(cv::Mat &image, double length, double angleDegrees);
// Defocus: a uniform disc of `radius` pixels, in place.
void defocus(cv::Mat &image, double radius);

} // namespace markerlabel::blur
