// The `yolo predict save_txt=True save_conf=True` line parser: either a detection with a finite
// box and a confidence in [0, 1] for a known class, or an error message.
#include "evaluation/predictionreader.h"
#include "fuzzcheck.h"

#include <QStringList>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const QHash<int, int> classes{{0, 101}, {1, 102}, {27, 302}};
    const QString text = QString::fromUtf8(reinterpret_cast<const char *>(data), qsizetype(size));
    for (const QString &line : text.split(u'\n')) {
        QString error;
        const std::optional<Detection> d =
            PredictionReader::parseLine(line, QSize(1280, 720), classes, &error);
        if (d) {
            fuzz::require(fuzz::finite(d->box), "finite box");
            fuzz::require(d->confidence >= 0 && d->confidence <= 1, "confidence in [0, 1]");
            fuzz::require(d->markerId == 101 || d->markerId == 102 || d->markerId == 302,
                          "known marker");
        } else {
            fuzz::require(!error.isEmpty(), "an error message for a refused line");
        }
    }
    return 0;
}
