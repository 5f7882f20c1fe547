#pragma once

// The one cv::Mat <-> QImage boundary, and decoding for detection. Internal to src/core.

#include "domain/types.h"
#include "media/imageio.h"
#include "media/pixelbudget.h"

#include <opencv2/core.hpp>

#include <memory>

namespace markerlabel {

struct DecodedImage {
    cv::Mat pixels; // 8-bit, EXIF orientation applied; empty on error
    QString error;
    FileIdentity file; // the bytes decoded (known once the file was read)
    // The pixels' share of a budget, held while the image lives (decodeImage with a budget).
    std::shared_ptr<PixelBudget::Lease> lease;
};

// Reads `path` and decodes it with OpenCV. `grayscale` decodes straight to one channel,
// which is what detection needs and is faster for JPEG.
// With a `budget`, its share is taken before decoding (by the header's size), so workers never
// hold more decoded pixels than the budget; the lease goes with the image.
DecodedImage decodeImage(const QString &path, bool grayscale, qint64 maxPixels = kMaxImagePixels,
                         PixelBudget *budget = nullptr);
// The same, to grey at half the width and height (rounded up). A JPEG is scaled while it is
// decoded (its transform averages the pixels), several times faster than decoding it whole;
// other formats are decoded whole and resized.
DecodedImage decodeHalvedGray(const QString &path, qint64 maxPixels = kMaxImagePixels);

QImage toQImage(const cv::Mat &mat);
cv::Mat toMat(const QImage &image); // 8-bit BGR copy

} // namespace markerlabel
