#include "detection/quadrefine.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace markerlabel::quadrefine {

namespace {
double sideLength(const aruco::Quad &q, int i)
{
    return cv::norm(q[size_t(i)] - q[size_t((i + 1) % 4)]);
}

// Bilinear grey level at `p`; false outside the image (a pixel in from its edge). Inlined:
// fitting a square samples the image some ten thousand times.
[[gnu::always_inline]] inline bool sample(const cv::Mat &gray, cv::Point2f p, float *value)
{
    if (p.x < 1 || p.y < 1 || p.x > float(gray.cols - 2) || p.y > float(gray.rows - 2))
        return false;
    const int x = int(p.x), y = int(p.y);
    const float fx = p.x - float(x), fy = p.y - float(y);
    const uchar *r0 = gray.ptr<uchar>(y), *r1 = gray.ptr<uchar>(y + 1);
    *value =
        (1 - fy) * ((1 - fx) * r0[x] + fx * r0[x + 1]) + fy * ((1 - fx) * r1[x] + fx * r1[x + 1]);
    return true;
}

aruco::Quad fromAffine(const std::array<double, 6> &a)
{
    // Centre (a0, a1), half side vectors u = (a2, a3) and v = (a4, a5).
    const cv::Point2f c{float(a[0]), float(a[1])}, u{float(a[2]), float(a[3])},
        v{float(a[4]), float(a[5])};
    return {c - u - v, c + u - v, c + u + v, c - u + v};
}

bool insideImage(const cv::Mat &gray, cv::Point2f p)
{
    return p.x >= 0 && p.y >= 0 && p.x <= float(gray.cols - 1) && p.y <= float(gray.rows - 1);
}

// edgeContrast with the samples `offset` px (0: a third of a cell) in and out of each side.
double contrastAcross(const cv::Mat &gray, const aruco::Quad &quad, double offset)
{
    if (quad.size() != 4)
        return 0;
    const cv::Point2f centre = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25f;
    double sum = 0;
    int count = 0, total = 0;
    for (int i = 0; i < 4; ++i) {
        const cv::Point2f a = quad[size_t(i)], b = quad[size_t((i + 1) % 4)];
        const double length = cv::norm(b - a);
        if (length < 1)
            return 0;
        cv::Point2f normal(float(-(b - a).y / length), float((b - a).x / length));
        if (normal.dot((a + b) * 0.5f - centre) < 0)
            normal = -normal; // outwards
        // By default a third of a DICT_ARUCO_ORIGINAL cell (7 per side) in and out: on the
        // border cell inside, on the margin outside, whatever the marker's size.
        const float across = float(offset > 0 ? offset : std::max(1.0, length / 21.0));
        constexpr int points = 12;
        for (int k = 0; k < points; ++k) {
            const cv::Point2f p = a + (b - a) * ((float(k) + 0.5f) / points);
            float in = 0, out = 0;
            ++total;
            if (sample(gray, p - normal * across, &in) && sample(gray, p + normal * across, &out))
                sum += out - in, ++count;
        }
    }
    return count >= total / 4 ? sum / count : 0;
}
} // namespace

double edgeContrast(const cv::Mat &gray, const aruco::Quad &quad)
{
    return contrastAcross(gray, quad, 0);
}

aruco::Quad refine(const cv::Mat &gray, const aruco::Quad &quad)
{
    if (quad.size() != 4)
        return quad;
    const cv::Point2f c = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25f;
    const cv::Point2f u = ((quad[1] + quad[2]) - (quad[0] + quad[3])) * 0.25f;
    const cv::Point2f v = ((quad[2] + quad[3]) - (quad[0] + quad[1])) * 0.25f;
    std::array<double, 6> a{c.x, c.y, u.x, u.y, v.x, v.y};
    const double side = std::min(sideLength(quad, 0), sideLength(quad, 1));
    // Coordinate ascent, coarse to fine: from a tenth of the side down to half a pixel, the
    // samples across the edge as far apart as the step, so the contrast is wide where the quad
    // may be far off and peaks on the edge where it is near. (At a fixed third of a cell it is
    // flat for a third of a cell around the edge.)
    const auto across = [&](double step) {
        return std::clamp(2 * step, 1.0, std::max(1.0, side / 21.0));
    };
    for (double step = std::max(0.5, side / 10); step >= 0.5; step /= 2) {
        double best = contrastAcross(gray, fromAffine(a), across(step));
        for (bool improved = true; improved;) {
            improved = false;
            for (size_t k = 0; k < a.size(); ++k)
                for (const double sign : {1.0, -1.0}) {
                    std::array<double, 6> trial = a;
                    trial[k] += sign * (k < 2 ? step : step / 2);
                    const double score = contrastAcross(gray, fromAffine(trial), across(step));
                    if (score > best + 1e-6) {
                        best = score, a = trial, improved = true;
                    }
                }
        }
    }
    aruco::Quad out = fromAffine(a);
    if (!std::all_of(out.cbegin(), out.cend(), [&](cv::Point2f p) { return insideImage(gray, p); }))
        return out;
    for (double step = std::max(0.5, side / 20); step >= 0.5; step /= 2) {
        double best = contrastAcross(gray, out, across(step));
        for (bool improved = true; improved;) {
            improved = false;
            for (size_t corner = 0; corner < 4; ++corner)
                for (const cv::Point2f d : {cv::Point2f(1, 0), cv::Point2f(-1, 0),
                                            cv::Point2f(0, 1), cv::Point2f(0, -1)}) {
                    aruco::Quad trial = out;
                    trial[corner] += d * float(step);
                    const double score = contrastAcross(gray, trial, across(step));
                    if (score > best + 1e-6) {
                        best = score, out = trial, improved = true;
                    }
                }
        }
    }
    return out;
}

namespace {
std::optional<cv::Point2f> lineIntersection(cv::Point2f a, cv::Point2f b, cv::Point2f c,
                                            cv::Point2f d)
{
    const cv::Point2f r = b - a, s = d - c;
    const float denominator = r.x * s.y - r.y * s.x;
    if (std::abs(denominator) < 1e-6f)
        return std::nullopt;
    const float t = ((c - a).x * s.y - (c - a).y * s.x) / denominator;
    return a + r * t;
}

// A dark region worth completing to a square: at least `minSide` across, at most 0.6 of the
// image, and not touching its border (cutmarkers' case).
bool sizedAwayFromBorder(const cv::Rect &bounds, cv::Size size, double minSide)
{
    const double largest = 0.6 * std::min(size.width, size.height);
    return std::max(bounds.width, bounds.height) >= minSide &&
           std::max(bounds.width, bounds.height) <= largest && bounds.x > 1 && bounds.y > 1 &&
           bounds.br().x < size.width - 1 && bounds.br().y < size.height - 1;
}
} // namespace

bool plausibleSquare(const aruco::Quad &quad, double minSide, double maxRatio)
{
    if (quad.size() != 4)
        return false;
    double shortest = 1e9, longest = 0;
    for (int i = 0; i < 4; ++i)
        shortest = std::min(shortest, sideLength(quad, i)),
        longest = std::max(longest, sideLength(quad, i));
    return shortest >= minSide && longest <= maxRatio * shortest &&
           cv::isContourConvex(std::vector<cv::Point2f>(quad.begin(), quad.end()));
}

namespace {
constexpr int kOutlineWindow = 23; // the window of the plain pass's re-read on the frame
}

cv::Mat localMean(const cv::Mat &gray)
{
    cv::Mat mean;
    cv::boxFilter(gray, mean, gray.type(), cv::Size(kOutlineWindow, kOutlineWindow),
                  cv::Point(-1, -1), true, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    return mean;
}

std::vector<std::vector<cv::Point>> darkOutlines(const cv::Mat &gray, double darkerBy)
{
    if (gray.cols < 16 || gray.rows < 16)
        return {};
    return darkOutlines(gray, localMean(gray), darkerBy);
}

std::vector<std::vector<cv::Point>> darkOutlines(const cv::Mat &gray, const cv::Mat &mean,
                                                 double darkerBy)
{
    if (gray.cols < 16 || gray.rows < 16)
        return {};
    // cv::adaptiveThreshold's dark pixels (THRESH_BINARY_INV: the grey level at most the mean
    // less the offset, rounded down), by OpenCV's vectorised saturating subtraction and
    // threshold instead of its pixel-by-pixel lookup.
    const int below = int(std::floor(darkerBy));
    cv::Mat dark;
    if (below >= 1) {
        cv::subtract(mean, gray, dark); // 0 where the pixel is lighter than the mean
        cv::threshold(dark, dark, below - 1, 255, cv::THRESH_BINARY);
    } else {
        cv::adaptiveThreshold(gray, dark, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV,
                              kOutlineWindow, darkerBy);
    }
    std::vector<std::vector<cv::Point>> contours, outer;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(dark, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    for (size_t i = 0; i < contours.size(); ++i)
        if (hierarchy[i][3] < 0 && contours[i].size() >= 4) // not a hole
            outer.push_back(std::move(contours[i]));
    return outer;
}

std::vector<aruco::Quad> findClippedSquares(const std::vector<std::vector<cv::Point>> &outlines,
                                            cv::Size size, double minSide)
{
    std::vector<aruco::Quad> squares;
    for (const std::vector<cv::Point> &contour : outlines) {
        if (contour.size() < 5 || !sizedAwayFromBorder(cv::boundingRect(contour), size, minSide))
            continue;
        // The hull: whatever covers the corner cuts a notch into the dark shape, and the hull
        // closes it with a straight clip. (The area test first: it needs no hull, and below it
        // the tests on the hull fail too.)
        const double area = cv::contourArea(contour);
        if (area < 0.5 * minSide * minSide)
            continue;
        std::vector<cv::Point> hull, polygon;
        cv::convexHull(contour, hull);
        const double hullArea = cv::contourArea(hull);
        if (hullArea < minSide * minSide || area < 0.5 * hullArea)
            continue; // thin strokes: texture, not a printed square
        cv::approxPolyDP(hull, polygon, 0.04 * cv::arcLength(hull, true), true);
        if (polygon.size() == 4) {
            // Something dark in front of a corner pulls the hull out there; the fit to the
            // marker's edges (refine) brings the corner back.
            const aruco::Quad square(polygon.begin(), polygon.end());
            if (plausibleSquare(square, minSide, 2.0))
                squares.push_back(square);
            continue;
        }
        if (polygon.size() != 5)
            continue;
        // Each side in turn as the clip across a corner: its neighbours, extended, meet there.
        for (size_t clip = 0; clip < 5; ++clip) {
            const cv::Point2f p0 = polygon[(clip + 4) % 5], p1 = polygon[clip],
                              p2 = polygon[(clip + 1) % 5], p3 = polygon[(clip + 2) % 5],
                              p4 = polygon[(clip + 3) % 5];
            const std::optional<cv::Point2f> corner = lineIntersection(p0, p1, p3, p2);
            if (!corner)
                continue;
            const aruco::Quad square{p4, p0, *corner, p3};
            if (plausibleSquare(square, minSide, 2.0) &&
                cv::norm(*corner - (p1 + p2) * 0.5f) < 0.7 * cv::norm(p3 - p0))
                squares.push_back(square);
        }
    }
    return squares;
}

std::vector<aruco::Quad> darkRectangles(const std::vector<std::vector<cv::Point>> &outlines,
                                        cv::Size size, double minSide)
{
    std::vector<aruco::Quad> rectangles;
    for (const std::vector<cv::Point> &contour : outlines) {
        if (!sizedAwayFromBorder(cv::boundingRect(contour), size, minSide))
            continue;
        std::array<cv::Point2f, 4> corners;
        cv::minAreaRect(contour).points(corners.data());
        aruco::Quad rectangle(corners.begin(), corners.end());
        if (plausibleSquare(rectangle, minSide, 3.0))
            rectangles.push_back(std::move(rectangle));
    }
    return rectangles;
}

} // namespace markerlabel::quadrefine
