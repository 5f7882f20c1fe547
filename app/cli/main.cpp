#include "cliapp.h"

#include <QCoreApplication>

int main(int argc, char *argv[])
{
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("markerlabel-cli"));
    QCoreApplication::setApplicationVersion(QStringLiteral(MARKERLABEL_VERSION));
    return markerlabel::CliApp::run(QCoreApplication::arguments());
}
