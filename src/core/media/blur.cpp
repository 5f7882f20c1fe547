#include "media/blur.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace markerlabel::blur {

cv::Mat motionKernel(double length, double angleDegrees)
{
    const double angle = angleDegrees * CV_PI / 180;
    const int size = int(std::ceil(length)) | 1;
    cv::Mat kernel(size, size, CV_32F, cv::Scalar(0));
    const cv::Point2d c(size / 2.0, size / 2.0);
    const cv::Point2d d(std::cos(angle) * length / 2, std::sin(angle) * length / 2);
    cv::line(kernel, cv::Point(cvRound(c.x - d.x - 0.5), cvRound(c.y - d.y - 0.5)),
             cv::Point(cvRound(c.x + d.x - 0.5), cvRound(c.y + d.y - 0.5)), cv::Scalar(1), 1,
             cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    return kernel;
}

cv::Mat defocusKernel(double radius)
{
    const int r = int(std::ceil(radius));
    cv::Mat kernel(2 * r + 1, 2 * r + 1, CV_32F, cv::Scalar(0));
    cv::circle(kernel, cv::Point(r, r), int(std::round(radius)), cv::Scalar(1), cv::FILLED,
               cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    return kernel;
}

void motion(cv::Mat &image, double length, double angleDegrees)
{
    if (length < 1.5)
        return;
    cv::filter2D(image, image, -1, motionKernel(length, angleDegrees), cv::Point(-1, -1), 0,
                 cv::BORDER_REFLECT);
}

void defocus(cv::Mat &image, double radius)
{
    if (radius < 0.8)
        return;
    cv::filter2D(image, image, -1, defocusKernel(radius), cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
}

} // namespace markerlabel::blur
