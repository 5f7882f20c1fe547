#include "detection/detectorconfig.h"

#include "detection/arucoadapter.h"

namespace markerlabel {

QJsonObject DetectorConfig::toJson() const
{
    return QJsonObject{{"markers", markers.toJson()},
                       {"min_marker_side", params.plain.minMarkerSide},
                       {"low_sharpness", params.gate.lowSharpness},
                       {"border_margin", params.flags.borderMargin},
                       {"passes", passes},
                       {"opencv", aruco::openCvVersion()},
                       {"rule_set", kRuleSetVersion},
                       {"params", params.toJson()}};
}

std::optional<DetectorConfig> DetectorConfig::fromJson(const QJsonObject &json, QString *error)
{
    DetectorConfig c;
    const std::optional<MarkerSet> markers =
        MarkerSet::fromJson(json.value(QLatin1String("markers")).toObject(), error);
    if (!markers)
        return std::nullopt;
    c.markers = *markers;
    c.passes = json.value(QLatin1String("passes")).toString(c.passes);
    if (json.contains(QLatin1String("params"))) {
        QString problem;
        const std::optional<DetectionParams> params =
            DetectionParams::fromJson(json.value(QLatin1String("params")).toObject(), &problem);
        if (!params) {
            if (error)
                *error = QStringLiteral("detector parameters: %1").arg(problem);
            return std::nullopt;
        }
        c.params = *params;
        return c;
    }
    DetectionParams &p = c.params;
    p.plain.minMarkerSide =
        json.value(QLatin1String("min_marker_side")).toInt(p.plain.minMarkerSide);
    p.gate.lowSharpness = json.value(QLatin1String("low_sharpness")).toDouble(p.gate.lowSharpness);
    p.flags.borderMargin = json.value(QLatin1String("border_margin")).toInt(p.flags.borderMargin);
    return c;
}

} // namespace markerlabel
