// The data.yaml reader: any text gives a result or an error, and what it reads, written again,
// reads back to the same names and splits.
#include "export/yoloformat.h"
#include "fuzzcheck.h"

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QString text = QString::fromUtf8(reinterpret_cast<const char *>(data), qsizetype(size));
    QString error;
    const std::optional<YoloFormatIo::DataYaml> yaml = YoloFormatIo::readDataYaml(text, &error);
    if (!yaml) {
        fuzz::require(!error.isEmpty(), "an error message for refused text");
        return 0;
    }
    const std::optional<YoloFormatIo::DataYaml> again =
        YoloFormatIo::readDataYaml(YoloFormatIo::writeDataYaml(*yaml, {}), &error);
    fuzz::require(again.has_value(), "written data.yaml reads back");
    fuzz::require(again->names == yaml->names, "names survive a round trip");
    fuzz::require(again->splits.keys() == yaml->splits.keys(), "splits survive a round trip");
    return 0;
}
