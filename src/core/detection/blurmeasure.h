#pragma once

// How blurred a frame is, measured the way blur hurts decoding. Internal to src/core.

#include <opencv2/core.hpp>

namespace markerlabel::blurmeasure {

// Blur along the frame's most blurred direction, in [0, 1]: for each of four directions, the
// share of the image's variation along that direction that a further 9-pixel streak along it
// would leave (Crété-Roffet's no-reference blur metric, per direction). Motion blur has a
// direction: on a textured scene an isotropic sharpness stays high under a long streak, but the
// variation along the streak is already gone. Defocus raises all four. `gray` is 8-bit, ideally
// at half size (noise averaged away). Stops at the first direction blurred more than `enough`.
double directionalBlur(const cv::Mat &gray, double enough = 1.0);

// directionalBlur(gray) > `above` (DetectionParams::gate.blurredFrame), stopping at the first
// direction that shows it.
bool blurredFrame(const cv::Mat &gray, double above);

} // namespace markerlabel::blurmeasure
