#pragma once

#include <QLocale>

namespace markerlabel {

// Installs the translation of the window's texts for `locale` (and Qt's own, for standard
// buttons), if there is one; returns whether MarkerLabel's was found. Translations are compiled
// into the program from translations/markerlabel_<language>.ts.
bool installTranslations(const QLocale &locale);

} // namespace markerlabel
