#pragma once

#include <QByteArrayView>
#include <QSize>
#include <QString>

namespace markerlabel {

// What an image file's header says of its format and size, read from its bytes alone: no
// decoder runs and nothing is allocated, so a file that only claims a huge size is measured
// before anything trusts it. JPEG (its SOF marker), PNG (IHDR), BMP, TIFF (the first IFD), WebP
// (VP8, VP8L, VP8X), PNM (P1-P7) and JPEG 2000 (JP2's ihdr box or a codestream's SIZ).
// Any thread; fuzzed (fuzz_image_header).
struct ImageHeaderInfo {
    QString format; // "jpeg", "png", "bmp", "tiff", "webp", "pnm", "jp2"; empty if none of them
    QSize size;     // as stored, before EXIF orientation; invalid when not told
    QString error;  // why the size is unknown (a damaged header, a format not read)
    bool ok() const { return size.isValid() && error.isEmpty(); }
};

ImageHeaderInfo readImageHeader(QByteArrayView bytes);

} // namespace markerlabel
