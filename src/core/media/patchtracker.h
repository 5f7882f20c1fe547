#pragma once

#include <QPointF>
#include <QRectF>
#include <QString>

#include <optional>

namespace markerlabel {

// Finds where an image region of one frame went in another frame of the same sequence, by
// normalised cross-correlation at half resolution around an expected place. Returns the new
// top-left of the region, or nullopt when the best match is weak.
std::optional<QPointF> trackPatch(const QString &fromImage, const QRectF &fromBox,
                                  const QString &toImage, const QPointF &expectedTopLeft,
                                  double searchRadius, double minScore = 0.55);

} // namespace markerlabel
