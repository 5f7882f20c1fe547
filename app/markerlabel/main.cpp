#include "mainwindow.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QMessageBox>

int main(int argc, char *argv[])
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("MarkerLabel"));
    QApplication::setApplicationVersion(QStringLiteral(MARKERLABEL_VERSION));
    QApplication::setOrganizationName(QStringLiteral("MarkerLabel"));

    QCommandLineParser parser;
    parser.setApplicationDescription(QApplication::translate("main", "Review ArUco marker labels."));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("PROJECT"), QApplication::translate("main", "Project file to open."));
    parser.process(app);

    markerlabel::MainWindow window;
    window.show();
    if (!parser.positionalArguments().isEmpty()) {
        QString error;
        if (!window.openProject(parser.positionalArguments().first(), &error))
            QMessageBox::warning(&window, QApplication::translate("main", "Cannot open project"), error);
    }
    return app.exec();
}
