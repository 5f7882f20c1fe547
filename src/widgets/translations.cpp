#include "translations.h"

#include <QCoreApplication>
#include <QLibraryInfo>
#include <QTranslator>

namespace markerlabel {

bool installTranslations(const QLocale &locale)
{
    // Kept for the life of the application, as QCoreApplication::installTranslator needs.
    static QTranslator qt;
    static QTranslator ours;
    QCoreApplication::removeTranslator(&qt);
    QCoreApplication::removeTranslator(&ours);
    if (qt.load(locale, QStringLiteral("qtbase"), QStringLiteral("_"),
                QLibraryInfo::path(QLibraryInfo::TranslationsPath)))
        QCoreApplication::installTranslator(&qt);
    if (!ours.load(locale, QStringLiteral("markerlabel"), QStringLiteral("_"),
                   QStringLiteral(":/i18n")))
        return false;
    QCoreApplication::installTranslator(&ours);
    return true;
}

} // namespace markerlabel
