#include "detection/blurmeasure.h"

#include "media/blur.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace markerlabel::blurmeasure {

namespace {
// The absolute difference of neighbours one step along (dx, dy), over the valid area.
cv::Mat stepDifference(const cv::Mat &image, int dx, int dy)
{
    const int w = image.cols - std::abs(dx), h = image.rows - std::abs(dy);
    const cv::Mat a = image(cv::Rect(std::max(0, dx), std::max(0, dy), w, h));
    const cv::Mat b = image(cv::Rect(std::max(0, -dx), std::max(0, -dy), w, h));
    cv::Mat d;
    cv::absdiff(a, b, d);
    return d;
}
} // namespace

double directionalBlur(const cv::Mat &gray, double enough)
{
    if (gray.cols < 32 || gray.rows < 32)
        return 0;
    cv::Mat image;
    gray.convertTo(image, CV_32F);
    cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8); // sensor noise would count as sharp detail
    struct Direction {
        int dx, dy;
        double degrees;
    };
    constexpr Direction directions[] = {{1, 0, 0}, {1, 1, 45}, {0, 1, 90}, {-1, 1, 135}};
    double worst = 0;
    cv::Mat reblurred, kept;
    for (const Direction &d : directions) {
        cv::filter2D(image, reblurred, -1, blur::motionKernel(9, d.degrees), cv::Point(-1, -1), 0,
                     cv::BORDER_REFLECT);
        const cv::Mat variation = stepDifference(image, d.dx, d.dy);
        // The variation a further streak leaves, capped at what there was: the variation lost
        // is then the total less this, without a pass for the difference and one for its sign.
        cv::min(variation, stepDifference(reblurred, d.dx, d.dy), kept);
        // 9 px kernels reach 4 px in: the margin where the border extension decides.
        const cv::Rect inner(8, 8, variation.cols - 16, variation.rows - 16);
        const double total = cv::sum(variation(inner))[0];
        if (total <= 1e-6)
            return 1; // flat: nothing to read
        worst = std::max(worst, cv::sum(kept(inner))[0] / total);
        if (worst > enough)
            break;
    }
    return worst;
}

bool blurredFrame(const cv::Mat &gray, double above)
{
    return directionalBlur(gray, above) > above;
}

} // namespace markerlabel::blurmeasure
