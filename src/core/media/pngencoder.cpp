#include "media/pngencoder.h"

#include <QtEndian>

#include <libdeflate.h>
#include <opencv2/core.hpp>

#include <memory>

// PNG (ISO/IEC 15948): signature, IHDR, one IDAT holding the zlib stream of the filtered rows
// (each row: a filter-type byte, then the row), IEND; every chunk with its CRC-32.

namespace markerlabel {

namespace {
void appendChunk(QByteArray &png, const char type[4], QByteArrayView data)
{
    const qsizetype start = png.size();
    png += QByteArray(4, '\0');
    qToBigEndian(quint32(data.size()), png.data() + start);
    png.append(type, 4);
    png.append(data.data(), data.size());
    const quint32 crc =
        quint32(libdeflate_crc32(0, png.constData() + start + 4, size_t(data.size() + 4)));
    png += QByteArray(4, '\0');
    qToBigEndian(crc, png.data() + png.size() - 4);
}
} // namespace

QByteArray encodePngFast(const cv::Mat &image)
{
    const int depth = image.depth();
    const int channels = image.channels();
    if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3) || image.empty())
        return {};
    const int sampleBytes = depth == CV_16U ? 2 : 1;
    const int pixelBytes = sampleBytes * channels;
    const qsizetype rowBytes = qsizetype(image.cols) * pixelBytes;
    // PNG wants RGB order and big-endian 16-bit samples: build each row so, then filter "sub"
    // (each byte minus the one a pixel before), which photographs compress well with.
    QByteArray filtered(qsizetype(image.rows) * (rowBytes + 1), Qt::Uninitialized);
    QByteArray row(rowBytes, Qt::Uninitialized);
    for (int y = 0; y < image.rows; ++y) {
        auto *out = reinterpret_cast<uchar *>(row.data());
        const uchar *in = image.ptr(y);
        for (int x = 0; x < image.cols; ++x) {
            for (int c = 0; c < channels; ++c) {
                const int from = (channels == 3 ? 2 - c : c) * sampleBytes; // BGR -> RGB
                if (sampleBytes == 2) {
                    quint16 v;
                    std::memcpy(&v, in + x * pixelBytes + from, 2);
                    qToBigEndian(v, out + x * pixelBytes + c * 2);
                } else {
                    out[x * pixelBytes + c] = in[x * pixelBytes + from];
                }
            }
        }
        auto *dest = reinterpret_cast<uchar *>(filtered.data()) + qsizetype(y) * (rowBytes + 1);
        dest[0] = 1; // filter type Sub
        for (qsizetype i = 0; i < pixelBytes; ++i)
            dest[1 + i] = out[i];
        for (qsizetype i = pixelBytes; i < rowBytes; ++i)
            dest[1 + i] = uchar(out[i] - out[i - pixelBytes]);
    }
    std::unique_ptr<libdeflate_compressor, decltype(&libdeflate_free_compressor)> compressor(
        libdeflate_alloc_compressor(1), libdeflate_free_compressor);
    if (!compressor)
        return {};
    QByteArray zlib(
        qsizetype(libdeflate_zlib_compress_bound(compressor.get(), size_t(filtered.size()))),
        Qt::Uninitialized);
    const size_t packed =
        libdeflate_zlib_compress(compressor.get(), filtered.constData(), size_t(filtered.size()),
                                 zlib.data(), size_t(zlib.size()));
    if (packed == 0)
        return {};
    zlib.resize(qsizetype(packed));

    QByteArray header(13, '\0');
    qToBigEndian(quint32(image.cols), header.data());
    qToBigEndian(quint32(image.rows), header.data() + 4);
    header[8] = char(sampleBytes * 8);       // bit depth
    header[9] = char(channels == 3 ? 2 : 0); // colour type: RGB or grey
    // compression 0 (deflate), filter method 0, no interlace
    QByteArray png("\x89PNG\r\n\x1a\n", 8);
    png.reserve(png.size() + zlib.size() + 64);
    appendChunk(png, "IHDR", header);
    appendChunk(png, "IDAT", zlib);
    appendChunk(png, "IEND", {});
    return png;
}

} // namespace markerlabel
