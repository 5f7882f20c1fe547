#include "detection/codescorer.h"

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace markerlabel::aruco {

namespace {
constexpr int kCellPixels = 8;

// Centred and scaled to unit length; empty if all values are equal (no pattern to compare).
std::vector<float> normalised(std::vector<float> v)
{
    const float mean = std::accumulate(v.begin(), v.end(), 0.0f) / float(v.size());
    double norm = 0;
    for (float &x : v) {
        x -= mean;
        norm += double(x) * x;
    }
    if (norm < 1e-9)
        return {};
    for (float &x : v)
        x = float(x / std::sqrt(norm));
    return v;
}
} // namespace

CodeScorer::CodeScorer(int dictionaryId)
{
    const int count = dictionarySize(dictionaryId);
    m_bits = markerBits(dictionaryId);
    m_bitsPerId.resize(size_t(count));
    for (int id = 0; id < count; ++id) {
        const cv::Mat m = renderMarker(dictionaryId, id, m_bits + 2);
        std::vector<float> bits;
        for (int y = 1; y <= m_bits; ++y)
            for (int x = 1; x <= m_bits; ++x)
                bits.push_back(m.at<uchar>(y, x) > 127 ? 1.0f : -1.0f);
        m_bitsPerId[size_t(id)] = bits;
    }
}

CodeScore CodeScorer::score(const cv::Mat &gray, const Quad &quad, std::vector<double> *fitPerId,
                            double minBorder) const
{
    CodeScore result;
    if (quad.size() != 4 || m_bits == 0)
        return result;
    // The candidate with a one-cell light margin around it, rectified.
    const int cells = m_bits + 2, canvasCells = cells + 2, side = canvasCells * kCellPixels;
    const float lo = float(kCellPixels), hi = float((cells + 1) * kCellPixels);
    const std::array<cv::Point2f, 4> square{cv::Point2f(lo, lo), cv::Point2f(hi, lo),
                                            cv::Point2f(hi, hi), cv::Point2f(lo, hi)};
    const cv::Mat toSquare = cv::getPerspectiveTransform(quad.data(), square.data());
    cv::Mat patch;
    cv::warpPerspective(gray, patch, toSquare, cv::Size(side, side), cv::INTER_LINEAR,
                        cv::BORDER_REPLICATE);
    // Which cells' centres lie inside the image (a pixel in from its edge).
    std::vector<cv::Point2f> centres, inImage;
    for (int y = 0; y < canvasCells; ++y)
        for (int x = 0; x < canvasCells; ++x)
            centres.emplace_back(float((x + 0.5) * kCellPixels), float((y + 0.5) * kCellPixels));
    cv::perspectiveTransform(centres, inImage, toSquare.inv());
    std::vector<bool> visible(centres.size());
    bool allVisible = true;
    for (size_t i = 0; i < inImage.size(); ++i) {
        visible[i] = inImage[i].x >= 1 && inImage[i].y >= 1 && inImage[i].x <= gray.cols - 2 &&
                     inImage[i].y <= gray.rows - 2;
        allVisible &= visible[i];
    }
    auto isVisible = [&](int x, int y) { return visible[size_t(y * canvasCells + x)]; };
    // Mean of each cell's central half: the edges of a cell carry its neighbours' blur.
    cv::Mat means(canvasCells, canvasCells, CV_32F);
    for (int y = 0; y < canvasCells; ++y)
        for (int x = 0; x < canvasCells; ++x)
            means.at<float>(y, x) = float(cv::mean(
                patch(cv::Rect(x * kCellPixels + kCellPixels / 4, y * kCellPixels + kCellPixels / 4,
                               kCellPixels / 2, kCellPixels / 2)))[0]);
    double border = 0, margin = 0;
    int borderCount = 0, marginCount = 0;
    for (int y = 0; y < canvasCells; ++y)
        for (int x = 0; x < canvasCells; ++x) {
            const int ring = std::min({x, y, canvasCells - 1 - x, canvasCells - 1 - y});
            if (!isVisible(x, y))
                continue;
            if (ring == 0)
                margin += means.at<float>(y, x), ++marginCount;
            else if (ring == 1)
                border += means.at<float>(y, x), ++borderCount;
        }
    if (borderCount == 0 || marginCount == 0)
        return result;
    border /= borderCount;
    margin /= marginCount;
    // The inner cells span from the border's darkness to at most the margin's light. A cell
    // outside the image gets NaN and stays out of the comparison.
    std::vector<float> inner;
    float innerMax = 0;
    for (int y = 2; y < cells; ++y)
        for (int x = 2; x < cells; ++x) {
            const bool seen = isVisible(x, y);
            inner.push_back(seen ? means.at<float>(y, x) : std::numeric_limits<float>::quiet_NaN());
            if (seen)
                innerMax = std::max(innerMax, means.at<float>(y, x));
            result.visibleBits += seen;
        }
    if (result.visibleBits < 4)
        return result;
    const double light = std::max(margin, double(innerMax));
    result.borderDark =
        light > border ? std::clamp((light - border) / std::max(1.0, light), 0.0, 1.0) : 0.0;
    if (result.borderDark < minBorder)
        return result;

    // Four readings, one per corner taken as the first: each is one rotation of the pattern.
    int bestId = -1, bestShift = 0;
    double best = -2;
    std::vector<double> bestPerId(m_bitsPerId.size(), -2);
    for (int shift = 0; shift < 4; ++shift) {
        std::vector<float> rotated(inner.size());
        // Starting the corners at q[shift] turns the rectified patch by `shift` quarter turns
        // counter-clockwise: the cell at (x, y) of that view is the cell at (y, n-1-x) here.
        for (int y = 0; y < m_bits; ++y)
            for (int x = 0; x < m_bits; ++x) {
                int sx = x, sy = y;
                for (int k = 0; k < shift; ++k) {
                    const int nx = m_bits - 1 - sy, ny = sx;
                    sx = nx, sy = ny;
                }
                rotated[size_t(y * m_bits + x)] = inner[size_t(sy * m_bits + sx)];
            }
        // Only the cells inside the image: the candidate's values and each code restricted to them.
        std::vector<size_t> seen;
        std::vector<float> values;
        for (size_t i = 0; i < rotated.size(); ++i)
            if (!std::isnan(rotated[i]))
                seen.push_back(i), values.push_back(rotated[i]);
        const std::vector<float> v = normalised(values);
        if (v.empty())
            return result;
        // Each code restricted to those cells, centred and scaled, without building it: for
        // bits c of +-1 over n cells, |c - mean| = sqrt(n - (sum c)^2 / n), and the candidate's
        // values are centred already, so the mean drops out of the product.
        const double n = double(seen.size());
        for (size_t id = 0; id < m_bitsPerId.size(); ++id) {
            const std::vector<float> &bits = m_bitsPerId[id];
            double dot = 0, sum = 0;
            for (size_t k = 0; k < seen.size(); ++k) {
                dot += double(v[k]) * bits[seen[k]];
                sum += bits[seen[k]];
            }
            const double norm2 = n - sum * sum / n;
            if (norm2 < 1e-9)
                continue; // the code is uniform on these cells: nothing to compare
            const double fit = dot / std::sqrt(norm2);
            bestPerId[id] = std::max(bestPerId[id], fit);
            if (fit > best)
                best = fit, bestId = int(id), bestShift = shift;
        }
    }
    double second = -2;
    for (size_t id = 0; id < bestPerId.size(); ++id)
        if (int(id) != bestId)
            second = std::max(second, bestPerId[id]);
    if (fitPerId)
        *fitPerId = bestPerId;
    result.id = bestId;
    result.fit = best;
    result.margin = best - second;
    for (int i = 0; i < 4; ++i)
        result.corners.push_back(quad[size_t((i + bestShift) % 4)]);
    return result;
}

} // namespace markerlabel::aruco
