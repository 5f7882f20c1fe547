// Not a test: the child process of TestMainWindow::killedWhileEditingKeepsEveryEdit. Opens a
// project in the real window and reviews frame after frame with keys (Space accepts, X excludes
// every fifth), printing each edit after the key press returned, when the window says it is saved.
// The test kills it with SIGKILL at a random moment and checks that every printed edit is in the
// project.
#include "mainwindow.h"

#include <QApplication>
#include <QListView>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

#include <cstdio>

using namespace markerlabel;

int main(int argc, char *argv[])
{
    QApplication app(argc, argv);
    if (argc != 2)
        return 2;
    QTemporaryDir settings;
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings.path());
    MainWindow window;
    window.resize(1000, 700);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window) ||
        !window.openProject(QString::fromLocal8Bit(argv[1])))
        return 1;
    auto *list = window.findChild<QListView *>(QStringLiteral("frameList"));
    list->setFocus();
    list->setCurrentIndex(window.frameModel()->index(0));
    std::printf("ready\n");
    std::fflush(stdout);
    for (int n = 0;; ++n) {
        const qint64 frame = window.currentFrameId();
        const bool exclude = n % 5 == 4;
        QTest::keyClick(list, exclude ? Qt::Key_X : Qt::Key_Space);
        std::printf("%lld %s\n", static_cast<long long>(frame), exclude ? "excluded" : "reviewed");
        std::fflush(stdout);
        if (exclude)
            QTest::keyClick(list, Qt::Key_D);
        if (list->currentIndex().row() + 1 >= window.frameModel()->rowCount())
            list->setCurrentIndex(
                window.frameModel()->index(0)); // round again: the same edits again
        QTest::qWait(3);
    }
}
