// rosbag2's metadata.yaml: any text gives the bag's files or an error that names the file (with
// its line), never a crash or a hang.
#include "bag/rosbag.h"
#include "fuzzcheck.h"

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray text(reinterpret_cast<const char *>(data), qsizetype(size));
    QString error;
    const std::optional<Rosbag2Metadata> metadata =
        parseRosbag2Metadata(text, QStringLiteral("metadata.yaml"), &error);
    if (!metadata) {
        fuzz::require(error.startsWith(QLatin1String("metadata.yaml")),
                      "an error naming the file for refused text");
        return 0;
    }
    for (const QString &file : metadata->files)
        fuzz::require(!file.isNull(), "file names are text");
    return 0;
}
