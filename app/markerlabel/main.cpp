#include "mainwindow.h"
#include "theme.h"
#include "translations.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>

#include <cstdio>

int main(int argc, char *argv[])
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("MarkerLabel"));
    QApplication::setApplicationVersion(QStringLiteral(MARKERLABEL_VERSION));
    QApplication::setOrganizationName(QStringLiteral("MarkerLabel"));
    QApplication::setDesktopFileName(QStringLiteral("io.github.markerlabel.MarkerLabel"));
    markerlabel::ThemeManager::apply(markerlabel::AppSettings::theme());
    markerlabel::installTranslations(QLocale());

    QCommandLineParser parser;
    parser.setApplicationDescription(
        QApplication::translate("main", "Review ArUco marker labels."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(
        QStringLiteral("PATH"),
        QApplication::translate("main",
                                "A project to open, or a folder or video to make one from."),
        QStringLiteral("[PROJECT | FOLDER | VIDEO]"));
    const QCommandLineOption screenshot(
        QStringLiteral("screenshot"),
        QApplication::translate("main", "Save a PNG of the window with PROJECT open, then quit."),
        QStringLiteral("FILE"));
    parser.addOption(screenshot);
    parser.process(app);

    markerlabel::MainWindow window; // restores the size it had last time
    if (parser.isSet(screenshot))
        window.resize(1280, 800); // screenshots for the docs: always the same size
    window.show();
    QString error;
    const bool opened = !parser.positionalArguments().isEmpty() &&
                        window.openPath(parser.positionalArguments().first(), &error);
    if (parser.isSet(screenshot)) {
        if (!opened) {
            std::fprintf(stderr, "markerlabel: %s\n",
                         qPrintable(error.isEmpty() ? QStringLiteral("no PROJECT given") : error));
            return 1;
        }
        QApplication::processEvents();
        return window.grab().save(parser.value(screenshot)) ? 0 : 1;
    }
    if (!error.isEmpty())
        QMessageBox::warning(&window, QApplication::translate("main", "Cannot open project"),
                             error);
    return app.exec();
}
