// The YOLO label line reader (detect, obb, pose): finite corners of a non-negative class, or an
// error; what it reads, written again, reads back to the same class.
#include "export/yoloformat.h"
#include "fuzzcheck.h"

#include <QStringList>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QString text = QString::fromUtf8(reinterpret_cast<const char *>(data), qsizetype(size));
    const QSize image(640, 480);
    for (const QString &line : text.split(u'\n')) {
        QString error;
        YoloFormat format = YoloFormat::Detect;
        const std::optional<YoloLabel> label =
            YoloFormatIo::parseLine(line, image, &error, &format);
        if (!label) {
            fuzz::require(!error.isEmpty(), "an error message for a refused line");
            continue;
        }
        fuzz::require(label->classIndex >= 0, "non-negative class");
        for (const QPointF &p : label->corners)
            fuzz::require(std::isfinite(p.x()) && std::isfinite(p.y()), "finite corners");
        const QString again =
            YoloFormatIo::formatLine(format, label->classIndex, label->corners, image);
        const std::optional<YoloLabel> reread =
            YoloFormatIo::parseLine(again, image, &error, &format);
        fuzz::require(reread && reread->classIndex == label->classIndex,
                      "written labels read back");
    }
    return 0;
}
