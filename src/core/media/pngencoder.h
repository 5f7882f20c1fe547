#pragma once

#include <QByteArray>

namespace cv {
class Mat;
}

namespace markerlabel {

// A fast lossless PNG of an 8- or 16-bit grey or BGR image: each row "sub"-filtered and the
// whole compressed by libdeflate at level 1 (about 3x faster than OpenCV's PNG writer at its
// fastest, and smaller), so frames from raw bag images are stored at the speed they are read.
// Empty for any other image type.
QByteArray encodePngFast(const cv::Mat &image);

} // namespace markerlabel
