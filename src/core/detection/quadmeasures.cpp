#include "detection/quadmeasures.h"

#include "detection/quadrefine.h"

#include <opencv2/imgproc.hpp>

#include <QSize>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace markerlabel::quads {

namespace {
constexpr QSize kSignatureSize(32, 18);

// The value nth_element would put at p of the way through |m|, from a histogram: every value of
// an 8-bit image or a 3x3 Sobel of one is a whole number below 1024.
double percentile(const cv::Mat &m, double p)
{
    std::array<int, 1024> counts{};
    for (int y = 0; y < m.rows; ++y) {
        if (m.depth() == CV_8U) {
            for (const uchar *v = m.ptr<uchar>(y), *end = v + m.cols; v != end; ++v)
                ++counts[*v];
        } else {
            for (const short *v = m.ptr<short>(y), *end = v + m.cols; v != end; ++v)
                ++counts[std::abs(int(*v))];
        }
    }
    const qsizetype rank = qsizetype(p * double(m.total() - 1));
    qsizetype seen = 0;
    for (size_t value = 0; value < counts.size(); ++value)
        if ((seen += counts[value]) > rank)
            return double(value);
    return double(counts.size() - 1);
}
} // namespace

double shortestSide(const aruco::Quad &q)
{
    double side = std::numeric_limits<double>::max();
    for (int i = 0; i < 4; ++i)
        side = std::min(side, double(cv::norm(q[i] - q[(i + 1) % 4])));
    return side;
}

Corners toCorners(const aruco::Quad &q)
{
    Corners c;
    for (int i = 0; i < 4; ++i)
        c[i] = QPointF(q[i].x, q[i].y);
    return c;
}

aruco::Quad scaled(const aruco::Quad &q, double factor)
{
    aruco::Quad out = q;
    for (cv::Point2f &p : out)
        p *= float(factor);
    return out;
}

double boxIou(const aruco::Quad &a, const aruco::Quad &b)
{
    const auto box = [](const aruco::Quad &q) {
        const cv::Rect2f r = cv::boundingRect(q);
        return QRectF(r.x, r.y, r.width, r.height);
    };
    return iou(box(a), box(b));
}

bool overlapsAny(const aruco::Quad &q, const std::vector<aruco::Quad> &found)
{
    const cv::Rect2f box = cv::boundingRect(q);
    for (const aruco::Quad &f : found)
        if ((box & cv::Rect2f(cv::boundingRect(f))).area() > 0)
            return true;
    return false;
}

cv::Rect grownInside(const cv::Rect &bounds, int pad, cv::Size size)
{
    return cv::Rect(bounds.x - pad, bounds.y - pad, bounds.width + 2 * pad,
                    bounds.height + 2 * pad) &
           cv::Rect(cv::Point(), size);
}

// Measured along both sides of the rectified square and the wider taken, because motion blur
// leaves edges parallel to the motion sharp: the grey range (5th to 95th percentile) over the
// steepest gradient (98th percentile of each direction, the smaller), in image pixels.
double edgeWidth(const cv::Mat &gray, const aruco::Quad &q)
{
    constexpr int side = 64;
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0),
                                            cv::Point2f(side, side), cv::Point2f(0, side)};
    cv::Mat patch, gx, gy;
    cv::warpPerspective(gray, patch, cv::getPerspectiveTransform(q.data(), square.data()),
                        cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Sobel(patch, gx, CV_16S, 1, 0); // 8-bit in: whole numbers, |value| <= 4 * 255
    cv::Sobel(patch, gy, CV_16S, 0, 1);
    const double range = percentile(patch, 0.95) - percentile(patch, 0.05);
    const double steepest =
        std::min(percentile(gx, 0.98), percentile(gy, 0.98)) / 8.0; // Sobel gains 8
    if (range < 10 || steepest <= 0)
        return 1e9; // no contrast: as blurred as it gets
    return range / steepest * shortestSide(q) / side;
}

bool blurredEdges(const cv::Mat &gray, const aruco::Quad &q, double blurredEdge)
{
    return edgeWidth(gray, q) > blurredEdge * shortestSide(q);
}

bool plausibleSquare(const aruco::Quad &q, double minSide)
{
    return quadrefine::plausibleSquare(q, minSide, 3.0);
}

bool isMarkerLike(const cv::Mat &gray, const aruco::Quad &q, const DetectionParams::Gate &gate)
{
    if (!plausibleSquare(q, gate.smallestReadable))
        return false;
    constexpr int cell = 4, cells = 7, side = cell * cells; // DICT_ARUCO_ORIGINAL's 5 bits + border
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0),
                                            cv::Point2f(side, side), cv::Point2f(0, side)};
    cv::Mat rectified, binary;
    cv::warpPerspective(gray, rectified, cv::getPerspectiveTransform(q.data(), square.data()),
                        cv::Size(side, side));
    cv::threshold(rectified, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    int borderDark = 0, innerDark = 0, borderCells = 0, innerCells = 0;
    for (int y = 0; y < cells; ++y) {
        for (int x = 0; x < cells; ++x) {
            const bool dark = cv::mean(binary(cv::Rect(x * cell, y * cell, cell, cell)))[0] < 128;
            const bool border = x == 0 || y == 0 || x == cells - 1 || y == cells - 1;
            (border ? borderCells : innerCells)++;
            if (dark)
                (border ? borderDark : innerDark)++;
        }
    }
    return borderDark >= gate.markerLikeBorder * borderCells &&
           innerDark >= gate.markerLikeInnerMin * innerCells &&
           innerDark <= gate.markerLikeInnerMax * innerCells;
}

bool softRead(const aruco::CodeScore &s, const DetectionParams::SoftDecoding &p)
{
    return s.id >= 0 && s.fit >= p.fit && s.margin >= p.margin && s.borderDark >= p.border;
}

double bestAllowedFit(const std::vector<double> &fitPerId, const MarkerSet &markers)
{
    double best = -2;
    for (size_t id = 0; id < fitPerId.size(); ++id)
        if (markers.allows(int(id)))
            best = std::max(best, fitPerId[id]);
    return best;
}

// Halving averages sensor noise away (at full size noise made heavily blurred frames look sharp)
// and keeps the edges of anything in focus.
double sharpnessOf(const cv::Mat &half)
{
    cv::Mat laplacian;
    cv::Laplacian(half, laplacian, CV_16S); // 16-bit holds any 3x3 Laplacian of 8-bit input
    // From the sum and the sum of squares: OpenCV's vectorised reductions take a third of
    // meanStdDev's time on 16-bit data, for the same variance.
    const double n = double(laplacian.total());
    const double mean = cv::sum(laplacian)[0] / n;
    return cv::norm(laplacian, cv::NORM_L2SQR) / n - mean * mean;
}

// From the half image: the same block means to a grey level, at a quarter of the reads.
QByteArray signatureOf(const cv::Mat &half)
{
    cv::Mat small;
    cv::resize(half, small, cv::Size(kSignatureSize.width(), kSignatureSize.height()), 0, 0,
               cv::INTER_AREA);
    return QByteArray(reinterpret_cast<const char *>(small.data), int(small.total()));
}

} // namespace markerlabel::quads
