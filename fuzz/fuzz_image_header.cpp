// The image header check every decode, import and export goes through: any bytes give a size or a
// reason, reading nothing outside them (ASan), and a size given is a real one.
#include "fuzzcheck.h"
#include "media/imageheader.h"

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    // A copy of exactly `size` bytes: any read past them is caught.
    const QByteArray bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    const ImageHeaderInfo info = readImageHeader(bytes);
    if (info.ok()) {
        fuzz::require(info.size.width() > 0 && info.size.height() > 0, "a positive size");
        fuzz::require(!info.format.isEmpty(), "a format with a size");
    } else {
        fuzz::require(!info.error.isEmpty(), "a reason without a size");
    }
    return 0;
}
