#include "cliapp.h"

#include <QDir>
#include <QGuiApplication>

#include <unistd.h>

int main(int argc, char *argv[])
{
    // A GUI application object for fonts (plots), on the offscreen platform unless one is chosen:
    // the CLI must run on machines without a display.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    // Qt warns on every start without a runtime folder (cron, CI, ssh): give it a private one.
    if (qEnvironmentVariableIsEmpty("XDG_RUNTIME_DIR")) {
        const QString runtime =
            QDir::temp().filePath(QStringLiteral("markerlabel-runtime-%1").arg(getuid()));
        if (QDir().mkpath(runtime) &&
            QFile::setPermissions(runtime, QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                               QFileDevice::ExeOwner))
            qputenv("XDG_RUNTIME_DIR", runtime.toLocal8Bit());
    }
    QGuiApplication app(argc, argv);
    QGuiApplication::setApplicationName(QStringLiteral("markerlabel-cli"));
    QGuiApplication::setApplicationVersion(QStringLiteral(MARKERLABEL_VERSION));
    return markerlabel::CliApp::run(QGuiApplication::arguments());
}
