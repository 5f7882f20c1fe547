#pragma once

#include "appsettings.h"

#include <QPalette>

namespace markerlabel {

// Light and dark palettes on the Fusion style, which draws both well on every platform.
// Theme::System follows the palette the platform gave the application at start (a dark desktop
// theme gives a dark window), or GTK_THEME's ":dark" variant.
namespace ThemeManager {
// Call once after the QApplication exists, before any window, so the system palette is known.
void rememberSystemPalette();
bool systemPrefersDark();
QPalette palette(bool dark);
// Applies `theme` to the whole application at once.
void apply(Theme theme);
bool isDark(const QPalette &palette);
} // namespace ThemeManager

} // namespace markerlabel
