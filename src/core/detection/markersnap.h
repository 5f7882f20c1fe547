#pragma once

#include "detection/framedetector.h"

namespace markerlabel::MarkerSnap {

// Where a person drew a box (or clicked four corners) and chose an ID: the marker's own four
// corners, as the project's detector reads them inside that region when it may read only that
// one ID — so its whitelist-constrained soft decoding also reads blurred markers — or nothing.
// Orientation comes with the read: corner 0 is the printed top-left.
std::optional<Corners> find(const DetectorConfig &project, const QString &imagePath,
                            const QRectF &region, int markerId, QString *error = nullptr);

} // namespace markerlabel::MarkerSnap
