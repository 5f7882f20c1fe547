#include "detection/deblur.h"

#include "detection/realfft.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace markerlabel::deblur {

std::optional<MotionEstimate> estimateMotion(const cv::Mat &gray, double minLength,
                                             double maxLength)
{
    const int reach = int(std::ceil(maxLength));
    if (gray.empty() || gray.cols < 4 * reach || gray.rows < 4 * reach)
        return std::nullopt;
    cv::Mat image;
    gray.convertTo(image, CV_32F);
    image -= cv::mean(image)[0];
    // A window keeps the image's borders from adding their own lines to the spectrum. (Frames
    // of a run share their size: one window per worker thread.)
    thread_local cv::Mat hanning;
    if (hanning.size() != image.size())
        cv::createHanningWindow(hanning, image.size(), CV_32F);
    image = image.mul(hanning);
    const RealFft2d &fft = RealFft2d::forSize(RealFft2d::fastSize(image.size()));
    const cv::Size size = fft.size();
    cv::Mat padded, spectrum;
    // (Zeros to the right; the zero rows below are the transform's.)
    cv::copyMakeBorder(image, padded, 0, 0, 0, size.width - image.cols, cv::BORDER_CONSTANT, 0);
    fft.forward(padded, spectrum);
    cv::Mat planes[2];
    cv::split(spectrum, planes);
    cv::magnitude(planes[0], planes[1], planes[0]);
    planes[0] += 1.0f;
    cv::log(planes[0], planes[0]);
    planes[1].setTo(0);
    cv::merge(planes, 2, spectrum);
    // The log spectrum is real and even, so its inverse transform is the (scaled) cepstrum, real
    // and even too. Only offsets up to `reach` (and a neighbour) down are read: only those rows
    // are transformed back.
    cv::Mat cepstrum;
    fft.inverse(spectrum, cepstrum, reach + 2);

    // Cepstrum at an offset from the origin; it is symmetric about the origin and periodic.
    auto value = [&](int dx, int dy) {
        if (dy < 0) {
            dx = -dx;
            dy = -dy;
        }
        return double(cepstrum.at<float>(dy, (dx + size.width) % size.width));
    };
    // By that symmetry half the disc around the origin is enough.
    double deepest = 0;
    cv::Point at;
    for (int dy = 0; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
            if (dy == 0 && dx < 0)
                continue;
            const double r = std::hypot(dx, dy);
            if (r < minLength || r > maxLength)
                continue;
            if (const double v = value(dx, dy); v < deepest) {
                deepest = v;
                at = cv::Point(dx, dy);
            }
        }
    }
    if (deepest >= 0)
        return std::nullopt;
    // Sub-pixel peak, a parabola through the neighbours in x and in y: at 8 px a whole pixel is
    // 7 degrees of direction.
    auto offset = [](double before, double centre, double after) {
        const double curvature = before - 2 * centre + after;
        return curvature > 0 ? std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5) : 0.0;
    };
    double x = at.x, y = at.y;
    x += offset(value(at.x - 1, at.y), deepest, value(at.x + 1, at.y));
    y += offset(value(at.x, at.y - 1), deepest, value(at.x, at.y + 1));
    double angle = std::atan2(y, x) * 180.0 / CV_PI;
    if (angle < 0)
        angle += 180.0;
    const double radius = std::hypot(x, y);
    double ring = 0;
    int ringPoints = 0;
    for (int dy = 0; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx)
            if (!(dy == 0 && dx < 0) && std::abs(std::hypot(dx, dy) - radius) < 0.5)
                ring += value(dx, dy), ++ringPoints;
    const double isotropy = ringPoints > 0 ? ring / ringPoints / deepest : 0;
    return MotionEstimate{radius, angle, isotropy};
}

cv::Mat wienerDeconvolve(const cv::Mat &gray, const cv::Mat &kernel, double noiseToSignal)
{
    return WienerRestorer(gray, std::max(kernel.cols, kernel.rows))
        .deconvolve(kernel, noiseToSignal);
}

WienerRestorer::WienerRestorer(const cv::Mat &gray, int largestKernel)
    : m_imageSize(gray.size())
    , m_pad(largestKernel)
{
    cv::Mat image, padded;
    gray.convertTo(image, CV_32F, 1.0 / 255.0);
    m_planeSize = RealFft2d::fastSize({image.cols + 2 * m_pad, image.rows + 2 * m_pad});
    cv::copyMakeBorder(image, padded, m_pad, m_planeSize.height - image.rows - m_pad, m_pad,
                       m_planeSize.width - image.cols - m_pad, cv::BORDER_REFLECT);
    RealFft2d::forSize(m_planeSize).forward(padded, m_spectrum);
}

cv::Mat WienerRestorer::deconvolve(const cv::Mat &kernel, double noiseToSignal) const
{
    CV_Assert(kernel.cols <= m_pad && kernel.rows <= m_pad);
    const RealFft2d &fft = RealFft2d::forSize(m_planeSize);
    const cv::Size size = m_planeSize;
    // The kernel on a periodic plane of the padded image's size, centred on the origin across
    // and in its first rows down, so that the transform skips the empty rows' row transforms.
    // That puts its centre `below` rows down, and the restored image as many rows up.
    const int below = kernel.rows / 2;
    cv::Mat psf = cv::Mat::zeros(kernel.rows, size.width, CV_32F); // the rest of the plane: zeros
    for (int y = 0; y < kernel.rows; ++y)
        for (int x = 0; x < kernel.cols; ++x)
            psf.at<float>(y, (x - kernel.cols / 2 + size.width) % size.width) =
                kernel.at<float>(y, x);
    cv::Mat psfSpectrum;
    fft.forward(psf, psfSpectrum);
    // F = G conj(H) / (|H|^2 + NSR)
    cv::Mat restoredSpectrum(m_spectrum.size(), CV_32FC2);
    const float nsr = float(noiseToSignal);
    for (int u = 0; u < m_spectrum.rows; ++u) {
        const cv::Vec2f *g = m_spectrum.ptr<cv::Vec2f>(u);
        const cv::Vec2f *h = psfSpectrum.ptr<cv::Vec2f>(u);
        cv::Vec2f *f = restoredSpectrum.ptr<cv::Vec2f>(u);
        for (int v = 0; v < m_spectrum.cols; ++v) { // (row u, column v: RealFft2d's layout)
            const float hr = h[v][0], hi = h[v][1];
            const float denominator = hr * hr + hi * hi + nsr;
            const float gr = g[v][0], gi = g[v][1];
            f[v] = cv::Vec2f((gr * hr + gi * hi) / denominator, (gi * hr - gr * hi) / denominator);
        }
    }
    cv::Mat restored;
    fft.inverse(restoredSpectrum, restored, m_pad - below + m_imageSize.height);
    cv::Mat result;
    restored(cv::Rect(m_pad, m_pad - below, m_imageSize.width, m_imageSize.height))
        .convertTo(result, CV_8U, 255.0);
    return result;
}

} // namespace markerlabel::deblur
