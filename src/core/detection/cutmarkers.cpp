#include "detection/cutmarkers.h"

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

// The square's remaining corners from its visible ones, in order around it: two (one side
// inside the image, the square extends away from the image's inside) or three (one corner cut).
std::optional<aruco::Quad> completeSquare(const std::vector<cv::Point2f> &inside,
                                          cv::Point2f towardsBorder)
{
    if (inside.size() == 3) {
        const cv::Point2f a = inside[0], b = inside[1], c = inside[2];
        return aruco::Quad{a, b, c, a + c - b};
    }
    if (inside.size() == 2) {
        const cv::Point2f a = inside[0], b = inside[1], side = b - a;
        cv::Point2f normal(-side.y, side.x);
        if (normal.dot(towardsBorder) < 0)
            normal = -normal;
        return aruco::Quad{a, b, b + normal, a + normal};
    }
    return std::nullopt;
}
} // namespace

std::vector<aruco::Quad> findCutSquares(const cv::Mat &gray, double minSide)
{
    std::vector<aruco::Quad> squares;
    if (gray.cols < 16 || gray.rows < 16)
        return squares;
    // Dark against the local mean, as OpenCV's candidates are found, with a window of its tuned
    // pass (at half size: markers of 40 to 200 px have cells of 3 to 14 px there).
    cv::Mat dark;
    cv::adaptiveThreshold(gray, dark, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY_INV, 23,
                          7);
    // Only a band along the border can hold the visible part of a cut square; tracing the
    // texture of the whole frame's inside cost as much as OpenCV's detection.
    const int band = std::max(int(4 * minSide), int(0.25 * std::min(gray.cols, gray.rows)));
    if (gray.cols > 2 * band + 2 && gray.rows > 2 * band + 2)
        dark(cv::Rect(band, band, gray.cols - 2 * band, gray.rows - 2 * band)).setTo(0);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(dark, contours, cv::RETR_EXTERNAL,
                     cv::CHAIN_APPROX_SIMPLE); // a cut marker's frame is outermost
    const cv::Point2f centre(float(gray.cols) / 2, float(gray.rows) / 2);
    const double largest = 0.6 * std::min(gray.cols, gray.rows);
    for (const std::vector<cv::Point> &contour : contours) {
        const cv::Rect bounds = cv::boundingRect(contour);
        if (std::max(bounds.width, bounds.height) < minSide ||
            std::max(bounds.width, bounds.height) > largest)
            continue;
        if (!onBorder(bounds.tl(), gray.size(), 1) &&
            !onBorder(bounds.br() - cv::Point(1, 1), gray.size(), 1))
            continue;
        // The hull, not the contour: where the border cuts the marker's black frame, its light
        // cells open to the outside and the dark region is no longer a filled square.
        std::vector<cv::Point> hull, polygon;
        cv::convexHull(contour, hull);
        if (cv::contourArea(contour) < 0.4 * cv::contourArea(hull))
            continue; // thin strokes: texture, not a printed square
        cv::approxPolyDP(hull, polygon, 0.04 * cv::arcLength(hull, true), true);
        if (polygon.size() < 4 || polygon.size() > 6)
            continue;
        // The corners away from the border, in the polygon's order starting after a border run.
        size_t start = 0;
        while (start < polygon.size() && !onBorder(polygon[start], gray.size(), 2))
            ++start;
        if (start == polygon.size())
            continue; // touches the border with no vertex on it: not cut
        std::vector<cv::Point2f> inside;
        cv::Point2f borderMean(0, 0);
        int borderCount = 0;
        for (size_t k = 1; k <= polygon.size(); ++k) {
            const cv::Point &p = polygon[(start + k) % polygon.size()];
            if (onBorder(p, gray.size(), 2)) {
                borderMean += cv::Point2f(p), ++borderCount;
                if (!inside.empty() && k < polygon.size())
                    break; // a second border run: not one square cut once
            } else {
                inside.emplace_back(p);
            }
        }
        if (borderCount == 0)
            continue;
        borderMean *= 1.0f / float(borderCount);
        const cv::Point2f towards = borderMean - (inside.empty() ? centre : inside[0]);
        const std::optional<aruco::Quad> square = completeSquare(inside, towards);
        if (!square)
            continue;
        double shortest = 1e9, longest = 0;
        for (int i = 0; i < 4; ++i) {
            const double l = length((*square)[size_t(i)] - (*square)[size_t((i + 1) % 4)]);
            shortest = std::min(shortest, l), longest = std::max(longest, l);
        }
        if (shortest < minSide || longest > 2.0 * shortest)
            continue;
        squares.push_back(*square);
    }
    return squares;
}

} // namespace markerlabel::cutmarkers
