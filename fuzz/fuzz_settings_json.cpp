// The JSON a project stores and reads back (detector configuration, marker set) and the text
// values the CLI and the settings take (ID lists, thresholds): any input, a value or an error,
// and a value read survives being written and read again.
#include "detection/framedetector.h"
#include "domain/markerset.h"
#include "evaluation/sweep.h"
#include "fuzzcheck.h"

#include <QJsonDocument>
#include <QJsonObject>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    const QJsonObject json = QJsonDocument::fromJson(bytes).object();
    QString error;
    if (const std::optional<DetectorConfig> config = DetectorConfig::fromJson(json, &error)) {
        const std::optional<DetectorConfig> again =
            DetectorConfig::fromJson(config->toJson(), &error);
        fuzz::require(again && again->toJson() == config->toJson(),
                      "detector configuration round trip");
    }
    if (const std::optional<MarkerSet> markers = MarkerSet::fromJson(json, &error)) {
        const std::optional<MarkerSet> again = MarkerSet::fromJson(markers->toJson(), &error);
        fuzz::require(again && again->toJson() == markers->toJson(), "marker set round trip");
    }
    const QString text = QString::fromUtf8(bytes.left(256));
    if (const std::optional<QList<int>> ids = MarkerSet::parseIdList(text, &error))
        for (int id : *ids)
            fuzz::require(id >= 0, "IDs are non-negative");
    if (const std::optional<QList<double>> thresholds = Sweep::parseThresholds(text, &error)) {
        fuzz::require(!thresholds->isEmpty() && thresholds->size() <= 1001,
                      "a bounded threshold list");
        for (double t : *thresholds)
            fuzz::require(t >= 0 && t <= 1, "thresholds in [0, 1]");
    }
    return 0;
}
