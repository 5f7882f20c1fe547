#pragma once

// The 2-D discrete Fourier transform of real planes, for the deblur pass. Internal to src/core.
//
// On PFFFT (third_party/pffft): real transforms along the rows, complex ones down the columns.
// For the planes the detector restores it takes about a third of cv::dft's time, which was
// 28 % of the robust passes' time.

#include <opencv2/core.hpp>

#include <memory>

namespace markerlabel::deblur {

class RealFft2d
{
public:
    // The smallest plane of at least `atLeast` that the transform takes: a width that is a
    // multiple of 32 and a height that is a multiple of 16, both with no prime factor above 5.
    static cv::Size fastSize(cv::Size atLeast);
    // One transform per plane size, made once per thread (the setups are small and read-only).
    static const RealFft2d &forSize(cv::Size size);

    explicit RealFft2d(cv::Size size); // `size` as fastSize gives
    ~RealFft2d();
    RealFft2d(const RealFft2d &) = delete;
    RealFft2d &operator=(const RealFft2d &) = delete;

    cv::Size size() const { return m_size; }

    // The half spectrum of `plane` (CV_32F, size().width wide), transposed: `spectrum` becomes
    // CV_32FC2 of width/2 + 1 rows by height columns, row u holding horizontal frequency u at every
    // vertical frequency v (the other half is its complex conjugate). A plane of fewer rows than
    // size().height stands for one padded with zero rows below (a kernel's, a windowed image's):
    // those rows are neither stored nor transformed.
    void forward(const cv::Mat &plane, cv::Mat &spectrum) const;
    // The real plane (CV_32F, size()) whose half spectrum is `spectrum`, divided by its number of
    // pixels so that inverse(forward(p)) is p. Only rows below `rows` are computed; the others
    // are left zero.
    void inverse(const cv::Mat &spectrum, cv::Mat &plane, int rows = -1) const;

private:
    struct Setups;
    std::unique_ptr<Setups> m_setups;
    cv::Size m_size;
};

} // namespace markerlabel::deblur
