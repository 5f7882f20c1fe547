#include "theme.h"

#include <QApplication>
#include <QStyle>
#include <QStyleFactory>

namespace markerlabel::ThemeManager {

namespace {
QPalette &systemPalette()
{
    static QPalette palette;
    return palette;
}
bool remembered = false;
} // namespace

void rememberSystemPalette()
{
    if (remembered)
        return;
    systemPalette() = QApplication::palette();
    remembered = true;
}

bool isDark(const QPalette &palette)
{
    return palette.color(QPalette::Window).lightness() < 128;
}

bool systemPrefersDark()
{
    rememberSystemPalette();
    const QString gtkTheme = qEnvironmentVariable("GTK_THEME");
    if (gtkTheme.endsWith(QLatin1String(":dark"), Qt::CaseInsensitive))
        return true;
    return isDark(systemPalette());
}

QPalette palette(bool dark)
{
    if (!dark) {
        QPalette light = QStyleFactory::create(QStringLiteral("Fusion"))->standardPalette();
        light.setColor(QPalette::Highlight, QColor(0x2a, 0x82, 0xda));
        return light;
    }
    QPalette p;
    const QColor window(0x2b, 0x2d, 0x30);
    const QColor base(0x1e, 0x1f, 0x22);
    const QColor text(0xe6, 0xe6, 0xe6);
    const QColor disabled(0x80, 0x80, 0x80);
    p.setColor(QPalette::Window, window);
    p.setColor(QPalette::WindowText, text);
    p.setColor(QPalette::Base, base);
    p.setColor(QPalette::AlternateBase, window);
    p.setColor(QPalette::ToolTipBase, base);
    p.setColor(QPalette::ToolTipText, text);
    p.setColor(QPalette::PlaceholderText, disabled);
    p.setColor(QPalette::Text, text);
    p.setColor(QPalette::Button, window);
    p.setColor(QPalette::ButtonText, text);
    p.setColor(QPalette::BrightText, Qt::red);
    p.setColor(QPalette::Link, QColor(0x5a, 0xb0, 0xff));
    p.setColor(QPalette::Highlight, QColor(0x2a, 0x82, 0xda));
    p.setColor(QPalette::HighlightedText, Qt::white);
    p.setColor(QPalette::Light, window.lighter(150));
    p.setColor(QPalette::Midlight, window.lighter(125));
    p.setColor(QPalette::Mid, window.darker(120));
    p.setColor(QPalette::Dark, window.darker(150));
    p.setColor(QPalette::Shadow, Qt::black);
    for (const QPalette::ColorRole role :
         {QPalette::WindowText, QPalette::Text, QPalette::ButtonText})
        p.setColor(QPalette::Disabled, role, disabled);
    return p;
}

void apply(Theme theme)
{
    rememberSystemPalette();
    if (QApplication::style()->name().compare(QLatin1String("fusion"), Qt::CaseInsensitive) != 0)
        QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
    const bool dark = theme == Theme::Dark || (theme == Theme::System && systemPrefersDark());
    // The platform's own colours where they match the wish; ours where they do not.
    QApplication::setPalette(isDark(systemPalette()) == dark ? systemPalette() : palette(dark));
}

} // namespace markerlabel::ThemeManager
