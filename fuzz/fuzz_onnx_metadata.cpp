// The ONNX metadata reader (a hand-written protobuf walk) and the Ultralytics `names` parser:
// any bytes, no crash, no read outside the buffer.
#include "evaluation/onnxdetector.h"
#include "fuzzcheck.h"

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    const QMap<QString, QString> metadata = OnnxDetector::readMetadata(bytes);
    for (auto it = metadata.cbegin(); it != metadata.cend(); ++it)
        fuzz::require(!it.key().isEmpty(), "metadata keys are never empty");
    const QMap<int, QString> names =
        OnnxDetector::parseNames(metadata.value(QStringLiteral("names"), QString::fromUtf8(bytes)));
    for (auto it = names.cbegin(); it != names.cend(); ++it)
        fuzz::require(it.key() >= 0, "class indices are non-negative");
    return 0;
}
