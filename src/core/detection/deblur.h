#pragma once

// Blind deblurring for the detector's deblur pass. Internal to src/core.

#include <opencv2/core.hpp>

#include <optional>

namespace markerlabel::deblur {

// Linear motion blur as estimated from an image: the blur streak's length in pixels and its
// direction in degrees (0..180, image axes).
struct MotionEstimate {
    double length = 0;
    double angleDegrees = 0;
    // The cepstrum's mean around the whole circle of the peak's radius, as a share of the peak:
    // near 0 for a streak (one direction), near 1 for defocus (a disc blurs every direction
    // alike, so its zeros are rings and its cepstrum dips all round).
    double isotropy = 0;
};

// Estimates linear motion blur from the cepstrum: a blur streak of length L puts regularly spaced
// zeros in the spectrum, which show up in the cepstrum as its deepest negative peak at the
// offset (L cos a, L sin a). Looks for streaks of minLength..maxLength pixels; nullopt for an
// image too small or flat to say.
std::optional<MotionEstimate> estimateMotion(const cv::Mat &gray, double minLength,
                                             double maxLength);

// Wiener deconvolution of an 8-bit grey image by `kernel` (normalised, centred) with the given
// noise-to-signal ratio; the result is 8-bit again, the image's size. Edges are reflected so they
// ring less.
cv::Mat wienerDeconvolve(const cv::Mat &gray, const cv::Mat &kernel, double noiseToSignal);

// The same for several kernels on one image: its padded spectrum is transformed once (a third
// of each further restoration's time). Kernels may be up to `largestKernel` pixels wide and high.
class WienerRestorer
{
public:
    WienerRestorer(const cv::Mat &gray, int largestKernel);
    cv::Mat deconvolve(const cv::Mat &kernel, double noiseToSignal) const;

private:
    cv::Mat m_spectrum; // RealFft2d's half spectrum of the padded image
    cv::Size m_planeSize;
    cv::Size m_imageSize;
    int m_pad = 0;
};

} // namespace markerlabel::deblur
