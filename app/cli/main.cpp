#include "cliapp.h"

#include <QGuiApplication>

int main(int argc, char *argv[])
{
    // A GUI application object for fonts (plots), on the offscreen platform unless one is chosen:
    // the CLI must run on machines without a display.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    QGuiApplication::setApplicationName(QStringLiteral("markerlabel-cli"));
    QGuiApplication::setApplicationVersion(QStringLiteral(MARKERLABEL_VERSION));
    return markerlabel::CliApp::run(QGuiApplication::arguments());
}
