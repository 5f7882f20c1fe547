#include "domain/types.h"

#include <algorithm>
#include <cmath>

namespace markerlabel {

namespace {
template<typename Enum, std::size_t N>
std::optional<Enum> lookup(const std::array<const char *, N> &names, const QString &text)
{
    for (std::size_t i = 0; i < N; ++i)
        if (text == QLatin1String(names[i]))
            return static_cast<Enum>(i);
    return std::nullopt;
}

constexpr std::array<const char *, 4> sourceNames{"aruco", "propagated", "manual", "model"};
constexpr std::array<const char *, 4> checkNames{"", "verified", "corrected", "unverified"};
constexpr std::array<const char *, 4> statusNames{"auto", "suggested", "accepted", "rejected"};
constexpr std::array<const char *, 4> reviewNames{"unreviewed", "reviewed", "negative", "excluded"};
constexpr std::array<const char *, 3> detectNames{"pending", "done", "failed"};
} // namespace

QString keyword(LabelSource source)
{
    return QString::fromLatin1(sourceNames[int(source)]);
}
QString keyword(LabelStatus status)
{
    return QString::fromLatin1(statusNames[int(status)]);
}
QString keyword(ModelCheck check)
{
    return QString::fromLatin1(checkNames[int(check)]);
}
QString keyword(ReviewState state)
{
    return QString::fromLatin1(reviewNames[int(state)]);
}
QString keyword(DetectState state)
{
    return QString::fromLatin1(detectNames[int(state)]);
}

std::optional<LabelSource> labelSourceFromString(const QString &text)
{
    return lookup<LabelSource>(sourceNames, text);
}
std::optional<LabelStatus> labelStatusFromString(const QString &text)
{
    return lookup<LabelStatus>(statusNames, text);
}
std::optional<ModelCheck> modelCheckFromString(const QString &text)
{
    return lookup<ModelCheck>(checkNames, text);
}
std::optional<ReviewState> reviewStateFromString(const QString &text)
{
    return lookup<ReviewState>(reviewNames, text);
}
std::optional<DetectState> detectStateFromString(const QString &text)
{
    return lookup<DetectState>(detectNames, text);
}

double iou(const QRectF &a, const QRectF &b)
{
    const QRectF i = a.intersected(b);
    const double inter = i.isValid() ? i.width() * i.height() : 0.0;
    const double uni = a.width() * a.height() + b.width() * b.height() - inter;
    return uni > 0 ? inter / uni : 0.0;
}

QRectF boundingBox(const Corners &corners)
{
    auto [minX, maxX] =
        std::minmax({corners[0].x(), corners[1].x(), corners[2].x(), corners[3].x()});
    auto [minY, maxY] =
        std::minmax({corners[0].y(), corners[1].y(), corners[2].y(), corners[3].y()});
    return QRectF(QPointF(minX, minY), QPointF(maxX, maxY));
}

bool fitsImage(const Corners &corners, int width, int height)
{
    if (width <= 0 || height <= 0)
        return false;
    for (const QPointF &p : corners)
        if (!(std::abs(p.x()) < 1e9) || !(std::abs(p.y()) < 1e9)) // NaN fails too
            return false;
    const QRectF box = boundingBox(corners);
    return box.width() > 0 && box.height() > 0 && box.right() >= 0 && box.bottom() >= 0 &&
           box.left() <= width && box.top() <= height;
}

} // namespace markerlabel
