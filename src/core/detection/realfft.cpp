#include "detection/realfft.h"

#include "pffft.h"

#include <cstdint>
#include <vector>

namespace markerlabel::deblur {

namespace {
bool smoothNumber(int n) // no prime factor above 5
{
    for (const int p : {2, 3, 5})
        while (n % p == 0)
            n /= p;
    return n == 1;
}

int nextFastLength(int atLeast, int multiple)
{
    int n = std::max(atLeast, multiple);
    n = (n + multiple - 1) / multiple * multiple;
    while (!smoothNumber(n))
        n += multiple;
    return n;
}

void checkAligned(const void *p) // PFFFT's SIMD loads need 16-byte alignment
{
    CV_Assert(reinterpret_cast<std::uintptr_t>(p) % 16 == 0);
}
} // namespace

struct RealFft2d::Setups {
    PFFFT_Setup *rows = nullptr;    // real, of the width
    PFFFT_Setup *columns = nullptr; // complex, of the height
    ~Setups()
    {
        if (rows)
            pffft_destroy_setup(rows);
        if (columns)
            pffft_destroy_setup(columns);
    }
};

cv::Size RealFft2d::fastSize(cv::Size atLeast)
{
    return {nextFastLength(atLeast.width, 32), nextFastLength(atLeast.height, 16)};
}

const RealFft2d &RealFft2d::forSize(cv::Size size)
{
    // A run's frames share their size: a worker thread meets one or two plane sizes.
    thread_local std::vector<std::unique_ptr<RealFft2d>> made;
    for (const std::unique_ptr<RealFft2d> &fft : made)
        if (fft->size() == size)
            return *fft;
    if (made.size() >= 8)
        made.erase(made.begin());
    made.push_back(std::make_unique<RealFft2d>(size));
    return *made.back();
}

RealFft2d::RealFft2d(cv::Size size)
    : m_setups(std::make_unique<Setups>())
    , m_size(size)
{
    CV_Assert(fastSize(size) == size);
    m_setups->rows = pffft_new_setup(size.width, PFFFT_REAL);
    m_setups->columns = pffft_new_setup(size.height, PFFFT_COMPLEX);
    CV_Assert(m_setups->rows && m_setups->columns);
}

RealFft2d::~RealFft2d() = default;

void RealFft2d::forward(const cv::Mat &plane, cv::Mat &spectrum) const
{
    CV_Assert(plane.type() == CV_32F && plane.cols == m_size.width && plane.rows <= m_size.height);
    const int width = m_size.width, height = m_size.height, half = width / 2;
    const int nonzeroRows = plane.rows;
    // Each row's real transform, ordered as PFFFT gives it: frequencies 0 and width/2 (both
    // real) share the first complex slot, then frequencies 1 .. width/2 - 1.
    cv::Mat rows(height, half, CV_32FC2);
    for (int y = 0; y < nonzeroRows; ++y) {
        checkAligned(plane.ptr<float>(y));
        pffft_transform_ordered(m_setups->rows, plane.ptr<float>(y), rows.ptr<float>(y), nullptr,
                                PFFFT_FORWARD);
    }
    rows.rowRange(nonzeroRows, height).setTo(cv::Scalar::all(0));
    // Transposed, each frequency's column is one contiguous row for the column transforms.
    spectrum.create(half + 1, height, CV_32FC2);
    cv::Mat columns = spectrum.rowRange(0, half);
    cv::transpose(rows, columns);
    cv::Vec2f *zero = spectrum.ptr<cv::Vec2f>(0), *nyquist = spectrum.ptr<cv::Vec2f>(half);
    for (int v = 0; v < height; ++v) {
        nyquist[v] = cv::Vec2f(zero[v][1], 0);
        zero[v][1] = 0;
    }
    for (int u = 0; u <= half; ++u) {
        checkAligned(spectrum.ptr<float>(u));
        pffft_transform_ordered(m_setups->columns, spectrum.ptr<float>(u), spectrum.ptr<float>(u),
                                nullptr, PFFFT_FORWARD);
    }
}

void RealFft2d::inverse(const cv::Mat &spectrum, cv::Mat &plane, int rows) const
{
    const int width = m_size.width, height = m_size.height, half = width / 2;
    CV_Assert(spectrum.type() == CV_32FC2 && spectrum.rows == half + 1 && spectrum.cols == height);
    if (rows < 0 || rows > height)
        rows = height;
    cv::Mat columns(half + 1, height, CV_32FC2);
    for (int u = 0; u <= half; ++u) {
        checkAligned(spectrum.ptr<float>(u));
        pffft_transform_ordered(m_setups->columns, spectrum.ptr<float>(u), columns.ptr<float>(u),
                                nullptr, PFFFT_BACKWARD);
    }
    // Frequencies 0 and width/2 of a real plane's rows are real: back into one slot.
    cv::Vec2f *zero = columns.ptr<cv::Vec2f>(0);
    const cv::Vec2f *nyquist = columns.ptr<cv::Vec2f>(half);
    for (int v = 0; v < height; ++v)
        zero[v][1] = nyquist[v][0];
    cv::Mat packedRows;
    cv::transpose(columns.rowRange(0, half).colRange(0, rows), packedRows);
    plane.create(m_size, CV_32F);
    const float scale = 1.0f / float(width) / float(height);
    for (int y = 0; y < rows; ++y) {
        float *out = plane.ptr<float>(y);
        checkAligned(packedRows.ptr<float>(y));
        checkAligned(out);
        pffft_transform_ordered(m_setups->rows, packedRows.ptr<float>(y), out, nullptr,
                                PFFFT_BACKWARD);
        for (int x = 0; x < width; ++x)
            out[x] *= scale;
    }
    plane.rowRange(rows, height).setTo(cv::Scalar::all(0));
}

} // namespace markerlabel::deblur
