#pragma once

#include "domain/types.h"

#include <QString>

namespace markerlabel {

// Whether a frame's image is still the one its labels were made on, checked as an export writes
// it: the file is there and a regular image file; its size and modification time are the ones
// recorded when it was annotated or, where they differ, its bytes hash the same; and its header
// gives the stored size (either way round: EXIF may turn it). Returns why not, or empty.
// Frames from before identities were recorded are checked by their size alone. Any thread.
QString imageNoLongerMatches(const Frame &frame, const QString &absolutePath);
// Only whether the image's bytes changed since (gone counts as changed): a stat where size and
// time agree, the bytes hashed only where they do not. For the sweep and assist, whose cached
// detections and ground truth are of the image as annotated.
bool imageChangedSince(const Frame &frame, const QString &absolutePath);

} // namespace markerlabel
