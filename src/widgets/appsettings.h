#pragma once

#include "detection/framedetector.h"

#include <QString>

namespace markerlabel {

enum class Theme { System, Light, Dark };

// The person's preferences, kept in QSettings: the colour theme and the detector defaults a new
// project starts with. Recent projects, window layout and keys live in QSettings too, next to
// the code that uses them (MainWindow, Shortcuts).
namespace AppSettings {
Theme theme();
void setTheme(Theme theme);
QString themeKeyword(Theme theme);

// Detector settings for projects that have none yet; a project keeps the ones it was annotated
// with.
DetectorConfig detectorDefaults();
void setDetectorDefaults(const DetectorConfig &config);
} // namespace AppSettings

} // namespace markerlabel
