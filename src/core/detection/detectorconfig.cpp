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
    const auto fail = [&](const QString &problem) -> std::optional<DetectorConfig> {
        if (error)
            *error = problem;
        return std::nullopt;
    };
    if (json.value(QLatin1String("rule_set")).toInt(0) > kRuleSetVersion)
        return fail(QStringLiteral("the detector record is of rule set %1, newer than this "
                                   "MarkerLabel's (%2)")
                        .arg(json.value(QLatin1String("rule_set")).toInt())
                        .arg(kRuleSetVersion));
    const QJsonValue given = json.value(QLatin1String("params"));
    if (!given.isUndefined() && !given.isObject())
        return fail(QStringLiteral("detector parameters: not an object of groups"));
    // A record without parameters names the three settings at its top level; they are checked
    // as the parameters are.
    QJsonObject params = given.toObject();
    if (given.isUndefined()) {
        const auto setting = [&](const char *group, const char *field) {
            if (!json.contains(QLatin1String(field)))
                return;
            QJsonObject g = params.value(QLatin1String(group)).toObject();
            g.insert(QLatin1String(field), json.value(QLatin1String(field)));
            params.insert(QLatin1String(group), g);
        };
        setting("plain", "min_marker_side");
        setting("gate", "low_sharpness");
        setting("flags", "border_margin");
    }
    QString problem;
    const std::optional<DetectionParams> read = DetectionParams::fromJson(params, &problem);
    if (!read)
        return fail(QStringLiteral("detector parameters: %1").arg(problem));
    c.params = *read;
    return c;
}

} // namespace markerlabel
