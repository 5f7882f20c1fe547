// The MCAP reader on any bytes: records, chunks (none, zstd, lz4) and CRCs, then the image
// messages they hold.
#include "fuzz_bag_records.h"

#include <QBuffer>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    auto buffer = std::make_unique<QBuffer>();
    buffer->setData(reinterpret_cast<const char *>(data), qsizetype(size));
    buffer->open(QIODevice::ReadOnly);
    const std::unique_ptr<BagStorageReader> reader = makeMcapReader(std::move(buffer));
    fuzz::readAllRecords(*reader);
    return 0;
}
