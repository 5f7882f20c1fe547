// Renders the pictures of the user guide from a real project on the offscreen platform, by
// driving the real window with the keys a person would press. Used by scripts/screenshot.sh.
#include "appsettings.h"
#include "dialogs/bagtopicdialog.h"
#include "dialogs/exportdialog.h"
#include "dialogs/idpicker.h"
#include "dialogs/settingsdialog.h"
#include "mainwindow.h"
#include "theme.h"

#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QListView>
#include <QSettings>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

#include <cstdio>

using namespace markerlabel;

namespace {
QString outDir;
int failures = 0;

void save(QWidget *widget, const char *name)
{
    QTest::qWait(150); // layouts, the image cache and lazy counts settle in the event loop
    const QString file = QDir(outDir).filePath(QString::fromLatin1(name));
    if (widget->grab().save(file)) {
        std::printf("wrote %s\n", qPrintable(file));
    } else {
        std::fprintf(stderr, "doc_screenshots: cannot write %s\n", qPrintable(file));
        ++failures;
    }
}

void press(QWidget *target, Qt::Key key, Qt::KeyboardModifiers modifiers = Qt::NoModifier)
{
    QTest::keyClick(target, key, modifiers);
    QTest::qWait(50);
}
} // namespace

int main(int argc, char *argv[])
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    if (argc != 3 && argc != 4) {
        std::fprintf(stderr, "usage: doc_screenshots PROJECT OUTDIR [ROSBAGS]\n");
        return 2;
    }
    outDir = QString::fromLocal8Bit(argv[2]);
    QDir().mkpath(outDir);
    // Default preferences, never the person's.
    QTemporaryDir settingsDir;
    QSettings::setDefaultFormat(QSettings::IniFormat);
    QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settingsDir.path());
    QApplication::setOrganizationName(QStringLiteral("MarkerLabelScreenshots"));
    ThemeManager::apply(Theme::Light);

    QSettings().setValue(
        QStringLiteral("recentProjects"),
        QStringList{QFileInfo(QString::fromLocal8Bit(argv[1])).absoluteFilePath()});
    MainWindow window;
    window.resize(1500, 900);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window))
        return 1;
    save(&window, "start.png");
    QString error;
    if (!window.openProject(QString::fromLocal8Bit(argv[1]), &error)) {
        std::fprintf(stderr, "doc_screenshots: %s\n", qPrintable(error));
        return 1;
    }
    auto *list = window.findChild<QListView *>(QStringLiteral("frameList"));
    list->setFocus();
    save(&window, "review.png");

    // The next frame that needs review, its first label selected, the ID picker narrowed by typing.
    window.setFilter(FrameFilter::NeedsReview);
    press(list, Qt::Key_Tab);
    save(&window, "needs-review.png");
    press(list, Qt::Key_I);
    if (auto *picker = window.findChild<IdPicker *>()) {
        QTest::keyClicks(picker->focusWidget() ? picker->focusWidget() : picker,
                         QStringLiteral("CS"));
        save(picker, "id-picker.png");
        press(picker->focusWidget() ? picker->focusWidget() : picker, Qt::Key_Escape);
    }

    window.setFilter(FrameFilter::HasSuggestions);
    save(&window, "suggestions.png");
    // The picker's popup took the focus (and the window's activation) with it; shortcuts need both.
    window.activateWindow();
    if (!QTest::qWaitForWindowActive(&window))
        std::fprintf(stderr, "doc_screenshots: the window did not become active again\n");
    list->setFocus();
    press(list, Qt::Key_E);
    save(&window, "hard-examples.png");
    press(list, Qt::Key_F1);
    save(&window, "help.png");
    press(window.focusWidget() ? window.focusWidget() : &window, Qt::Key_Escape);

    {
        SettingsDialog settings(&window);
        settings.show();
        settings.findChild<QTabWidget *>(QStringLiteral("settingsTabs"))->setCurrentIndex(1);
        save(&settings, "settings.png");
    }
    if (ExportDialog *dialog = window.openExportDialog()) {
        save(dialog, "export.png");
        dialog->close();
    }
    // The topic choice of a bag import, over two of ../shared/rosbags (when given).
    if (const QString bags = QCoreApplication::arguments().value(3); !bags.isEmpty()) {
        BagTopicDialog topics({RosBag::list(QDir(bags).filePath("r2_mcap_multitopic_zstd")),
                               RosBag::list(QDir(bags).filePath("r1_mono8_bayer_bz2.bag"))},
                              &window);
        topics.show();
        topics.setChecked(QDir(bags).absoluteFilePath("r1_mono8_bayer_bz2.bag"),
                          "/camera/image_mono", false);
        save(&topics, "bag-topics.png");
    }
    window.setFilter(FrameFilter::All);
    ThemeManager::apply(Theme::Dark);
    save(&window, "review-dark.png");
    return failures == 0 ? 0 : 1;
}
