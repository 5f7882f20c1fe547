#include "media/patchtracker.h"

#include "media/cvimage.h"

#include <opencv2/imgproc.hpp>

namespace markerlabel {

cv::Mat halvedForTracking(const QString &path)
{
    return decodeHalvedGray(path).pixels;
}

std::optional<QPointF> trackPatch(const cv::Mat &a, const QRectF &fromBox, const cv::Mat &b,
                                  const QPointF &expectedTopLeft, double searchRadius,
                                  double minScore)
{
    if (a.empty() || b.empty())
        return std::nullopt;
    constexpr double s = 0.5;
    const cv::Rect patch = cv::Rect(int(fromBox.x() * s), int(fromBox.y() * s),
                                    int(fromBox.width() * s), int(fromBox.height() * s)) &
                           cv::Rect(0, 0, a.cols, a.rows);
    if (patch.width < 8 || patch.height < 8)
        return std::nullopt;
    const int r = int(searchRadius * s);
    const cv::Rect window =
        cv::Rect(int(expectedTopLeft.x() * s) - r, int(expectedTopLeft.y() * s) - r,
                 patch.width + 2 * r, patch.height + 2 * r) &
        cv::Rect(0, 0, b.cols, b.rows);
    if (window.width <= patch.width || window.height <= patch.height)
        return std::nullopt;
    cv::Mat score;
    cv::matchTemplate(b(window), a(patch), score, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
    if (best < minScore)
        return std::nullopt;
    return QPointF((window.x + at.x) / s, (window.y + at.y) / s);
}

} // namespace markerlabel
