#pragma once

#include <QPointF>
#include <QRectF>
#include <QString>

#include <opencv2/core.hpp>

#include <optional>

namespace markerlabel {

// Finds where an image region of one frame went in another frame of the same sequence, by
// normalised cross-correlation at half resolution around an expected place, on images prepared
// by halvedForTracking() (an image several suggestions look at is decoded once). Returns the new
// top-left of the region, or nullopt when the best match is weak or an image is empty.
std::optional<QPointF> trackPatch(const cv::Mat &fromHalved, const QRectF &fromBox,
                                  const cv::Mat &toHalved, const QPointF &expectedTopLeft,
                                  double searchRadius, double minScore = 0.55);
// `path` decoded to grey at half resolution; empty where it cannot be decoded.
cv::Mat halvedForTracking(const QString &path);

} // namespace markerlabel
