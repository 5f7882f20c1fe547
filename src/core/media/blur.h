#pragma once

// Blur kernels shared by the demo generator and blur synthesis. Internal to src/core.

#include <opencv2/core.hpp>

namespace markerlabel::blur {

// Linear motion blur of `length` pixels at `angleDegrees`, in place; any depth and channels.
void motion(cv::Mat &image, double length, double angleDegrees);
// Defocus: a uniform disc of `radius` pixels, in place.
void defocus(cv::Mat &image, double radius);

} // namespace markerlabel::blur
