#include "detection/cutmarkers.h"

#include "detection/quadrefine.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace markerlabel::cutmarkers {

namespace {
bool onBorder(const cv::Point &p, cv::Size size, int tolerance)
{
    return p.x <= tolerance || p.y <= tolerance || p.x >= size.width - 1 - tolerance ||
           p.y >= size.height - 1 - tolerance;
}

double length(cv::Point2f v)
{
    return std::hypot(double(v.x), double(v.y));
}

// Squares that fit the visible corners, in order around each: three (one corner cut: the fourth
// opposite the middle one), two (one whole side inside the image: the square extends from it
// towards the border, as deep as the side or foreshortened, square to it or along the slanted
// sides the outline shows) or one (only a corner inside: two sides run from it to the border,
// their lengths unknown, so a few lengths of each from its visible part up).
std::vector<aruco::Quad> completeSquares(const std::vector<cv::Point2f> &inside,
                                         const cv::Point2f &firstBorder,
                                         const cv::Point2f &lastBorder, cv::Point2f towardsBorder)
{
    if (inside.size() == 3) {
        const cv::Point2f a = inside[0], b = inside[1], c = inside[2];
        return {aruco::Quad{a, b, c, a + c - b}};
    }
    if (inside.size() == 2) {
        // The side across the cut is foreshortened when the marker is turned away: a few depths.
        const cv::Point2f a = inside[0], b = inside[1], side = b - a;
        cv::Point2f normal(-side.y, side.x);
        if (normal.dot(towardsBorder) < 0)
            normal = -normal;
        std::vector<aruco::Quad> squares;
        for (const float depth : {1.0f, 0.8f, 0.6f})
            squares.push_back({a, b, b + normal * depth, a + normal * depth});
        // Along the sides the outline shows running to the border, which a marker in perspective
        // holds at a slant, as deep as the side or deeper: its hidden corners lie past the border.
        const cv::Point2f toA = lastBorder - a, toB = firstBorder - b;
        const double seenA = length(toA), seenB = length(toB), across = length(side);
        if (seenA >= 1 && seenB >= 1) {
            const cv::Point2f ua = toA * float(1.0 / seenA), ub = toB * float(1.0 / seenB);
            if (ua.dot(ub) > 0.7f && ua.dot(normal) > 0 && ub.dot(normal) > 0)
                for (const double depth : {0.8, 1.0, 1.25, 1.5}) {
                    const float l = float(depth * across);
                    if (l > seenA && l > seenB)
                        squares.push_back({a, b, b + ub * l, a + ua * l});
                }
        }
        return squares;
    }
    if (inside.size() == 1) {
        const cv::Point2f c = inside[0], toLast = lastBorder - c, toFirst = firstBorder - c;
        const double seenU = length(toLast), seenV = length(toFirst);
        if (seenU < 1 || seenV < 1)
            return {};
        const cv::Point2f u = toLast * float(1.0 / seenU), v = toFirst * float(1.0 / seenV);
        // Each side as long as its visible part or longer, independently: in perspective one
        // side may end just past the border while the other runs far beyond it.
        std::vector<aruco::Quad> squares;
        for (const double growU : {1.05, 1.3, 1.6, 2.0})
            for (const double growV : {1.05, 1.3, 1.6, 2.0}) {
                const cv::Point2f sideU = u * float(seenU * growU),
                                  sideV = v * float(seenV * growV);
                squares.push_back({c, c + sideU, c + sideU + sideV, c + sideV});
            }
        return squares;
    }
    return {};
}
} // namespace

std::vector<aruco::Quad> findCutSquares(const cv::Mat &gray, double minSide)
{
    return findCutSquares(quadrefine::darkOutlines(gray), gray.size(), minSide);
}

std::vector<aruco::Quad> findCutSquares(const std::vector<std::vector<cv::Point>> &outlines,
                                        cv::Size size, double minSide)
{
    std::vector<aruco::Quad> squares;
    const cv::Point2f centre(float(size.width) / 2, float(size.height) / 2);
    const double largest = 0.6 * std::min(size.width, size.height);
    for (const std::vector<cv::Point> &contour : outlines) {
        const cv::Rect bounds = cv::boundingRect(contour);
        if (std::max(bounds.width, bounds.height) < minSide ||
            std::max(bounds.width, bounds.height) > largest)
            continue;
        if (!onBorder(bounds.tl(), size, 1) && !onBorder(bounds.br() - cv::Point(1, 1), size, 1))
            continue;
        // The hull, not the contour: where the border cuts the marker's black frame, its light
        // cells open to the outside and the dark region is no longer a filled square.
        std::vector<cv::Point> hull, polygon;
        cv::convexHull(contour, hull);
        if (cv::contourArea(contour) < 0.4 * cv::contourArea(hull))
            continue; // thin strokes: texture, not a printed square
        cv::approxPolyDP(hull, polygon, 0.04 * cv::arcLength(hull, true), true);
        // Three corners where the border cuts off two of the square's (the third vertex on it).
        if (polygon.size() < 3 || polygon.size() > 6)
            continue;
        // The corners away from the border, in the polygon's order starting after a border run.
        size_t start = 0;
        while (start < polygon.size() && !onBorder(polygon[start], size, 2))
            ++start;
        if (start == polygon.size())
            continue; // touches the border with no vertex on it: not cut
        std::vector<cv::Point2f> inside;
        cv::Point2f borderMean(0, 0);
        int borderCount = 0;
        // The first run of inside corners, and the border vertices before and after it.
        cv::Point2f before(polygon[start]), after(polygon[start]);
        for (size_t k = 1; k <= polygon.size(); ++k) {
            const cv::Point &p = polygon[(start + k) % polygon.size()];
            if (onBorder(p, size, 2)) {
                borderMean += cv::Point2f(p), ++borderCount;
                if (!inside.empty()) {
                    after = cv::Point2f(p);
                    break;
                }
            } else {
                if (inside.empty())
                    before = cv::Point2f(polygon[(start + k - 1) % polygon.size()]);
                inside.emplace_back(p);
            }
        }
        if (borderCount == 0)
            continue;
        borderMean *= 1.0f / float(borderCount);
        const cv::Point2f towards = borderMean - (inside.empty() ? centre : inside[0]);
        for (const aruco::Quad &square : completeSquares(inside, after, before, towards))
            if (quadrefine::plausibleSquare(square, minSide, 2.0))
                squares.push_back(square);
    }
    return squares;
}

std::vector<aruco::Quad> depthGuesses(const aruco::Quad &square, cv::Size size)
{
    const auto outside = [&](cv::Point2f p) {
        return p.x < 0 || p.y < 0 || p.x > float(size.width - 1) || p.y > float(size.height - 1);
    };
    if (square.size() != 4)
        return {};
    int hidden = -1;
    for (int i = 0; i < 4; ++i)
        if (outside(square[size_t(i)]) && outside(square[size_t((i + 1) % 4)])) {
            if (hidden >= 0)
                return {};
            hidden = i;
        }
    if (hidden < 0)
        return {};
    // Side `hidden` runs from corner h0 to h1; the side across, from a1 (next to h1) to a0.
    const size_t h0 = size_t(hidden), h1 = (h0 + 1) % 4, a1 = (h0 + 2) % 4, a0 = (h0 + 3) % 4;
    const cv::Point2f toH0 = square[h0] - square[a0], toH1 = square[h1] - square[a1];
    const double l0 = length(toH0), l1 = length(toH1), across = length(square[a1] - square[a0]);
    if (l0 < 1 || l1 < 1 || across < 1)
        return {};
    std::vector<aruco::Quad> squares;
    for (const double depth : {0.75, 0.85, 0.95, 1.05, 1.15, 1.25, 1.35}) {
        aruco::Quad guess = square;
        guess[h0] = square[a0] + toH0 * float(depth * across / l0);
        guess[h1] = square[a1] + toH1 * float(depth * across / l1);
        squares.push_back(guess);
    }
    return squares;
}

} // namespace markerlabel::cutmarkers
