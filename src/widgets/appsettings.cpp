#include "appsettings.h"

#include <QSettings>

namespace markerlabel::AppSettings {

namespace {
const char *const themeKeywords[] = {"system", "light", "dark"};
}

QString themeKeyword(Theme theme)
{
    return QString::fromLatin1(themeKeywords[int(theme)]);
}

Theme theme()
{
    const QString stored = QSettings().value(QStringLiteral("appearance/theme")).toString();
    for (int i = 0; i < 3; ++i)
        if (stored == QLatin1String(themeKeywords[i]))
            return Theme(i);
    return Theme::System;
}

void setTheme(Theme theme)
{
    QSettings().setValue(QStringLiteral("appearance/theme"), themeKeyword(theme));
}

DetectorConfig detectorDefaults()
{
    QSettings settings;
    settings.beginGroup(QStringLiteral("detector"));
    DetectorConfig config;
    const QString passes = settings.value(QStringLiteral("passes"), config.passes).toString();
    if (passes == QLatin1String("robust") || passes == QLatin1String("default"))
        config.passes = passes;
    bool ok = false;
    if (const int side = settings.value(QStringLiteral("minMarkerSide")).toInt(&ok);
        ok && side >= 1)
        config.params.plain.minMarkerSide = side;
    if (const double sharpness = settings.value(QStringLiteral("lowSharpness")).toDouble(&ok);
        ok && sharpness >= 0)
        config.params.gate.lowSharpness = sharpness;
    return config;
}

void setDetectorDefaults(const DetectorConfig &config)
{
    QSettings settings;
    settings.beginGroup(QStringLiteral("detector"));
    settings.setValue(QStringLiteral("passes"), config.passes);
    settings.setValue(QStringLiteral("minMarkerSide"), config.params.plain.minMarkerSide);
    settings.setValue(QStringLiteral("lowSharpness"), config.params.gate.lowSharpness);
}

} // namespace markerlabel::AppSettings
