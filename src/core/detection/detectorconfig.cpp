#include "detection/detectorconfig.h"

#include "detection/arucoadapter.h"

namespace markerlabel {

QJsonObject DetectorConfig::toJson() const
{
    return QJsonObject{{"markers", markers.toJson()},
                       {"min_marker_side", minMarkerSide},
                       {"low_sharpness", lowSharpness},
                       {"border_margin", borderMargin},
                       {"passes", passes},
                       {"opencv", aruco::openCvVersion()}};
}

std::optional<DetectorConfig> DetectorConfig::fromJson(const QJsonObject &json, QString *error)
{
    DetectorConfig c;
    const std::optional<MarkerSet> markers =
        MarkerSet::fromJson(json.value(QLatin1String("markers")).toObject(), error);
    if (!markers)
        return std::nullopt;
    c.markers = *markers;
    c.minMarkerSide = json.value(QLatin1String("min_marker_side")).toInt(c.minMarkerSide);
    c.lowSharpness = json.value(QLatin1String("low_sharpness")).toDouble(c.lowSharpness);
    c.borderMargin = json.value(QLatin1String("border_margin")).toInt(c.borderMargin);
    c.passes = json.value(QLatin1String("passes")).toString(c.passes);
    return c;
}

} // namespace markerlabel
