// The MCAP reader on any bytes: the summary (footer, channels, statistics), then the records,
// chunks (none, zstd, lz4) and CRCs, and the image messages they hold.
#include "fuzz_bag_records.h"

#include <QBuffer>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    auto buffer = std::make_unique<QBuffer>();
    buffer->setData(reinterpret_cast<const char *>(data), qsizetype(size));
    buffer->open(QIODevice::ReadOnly);
    if (const std::optional<McapSummary> summary = readMcapSummary(*buffer)) // the window's listing
        fuzz::require(summary->messageCounts.size() == summary->connections.size(),
                      "a count per channel");
    buffer->seek(0);
    const std::unique_ptr<BagStorageReader> reader = makeMcapReader(std::move(buffer));
    fuzz::readAllRecords(*reader);
    return 0;
}
