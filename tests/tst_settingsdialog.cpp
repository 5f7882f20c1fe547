#include "appsettings.h"
#include "dialogs/settingsdialog.h"
#include "mainwindow.h"
#include "shortcuts.h"
#include "testsupport.h"
#include "theme.h"

#include <QApplication>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QKeySequenceEdit>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

// Drives the settings dialog with keys and clicks and checks QSettings, the application palette
// and what the next annotation run uses.
class TestSettingsDialog : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;

    static void clickOk(SettingsDialog &dialog)
    {
        auto *buttons = dialog.findChild<QDialogButtonBox *>();
        QTest::mouseClick(buttons->button(QDialogButtonBox::Ok), Qt::LeftButton);
    }
    // Chooses the combo entry whose data is `data` the way a person does: focus, then arrow keys.
    static void chooseByKeys(QComboBox *combo, const QVariant &data)
    {
        combo->setFocus();
        const int target = combo->findData(data);
        QVERIFY(target >= 0);
        while (combo->currentIndex() < target)
            QTest::keyClick(combo, Qt::Key_Down);
        while (combo->currentIndex() > target)
            QTest::keyClick(combo, Qt::Key_Up);
    }
    static void typeInto(QAbstractSpinBox *spin, const QString &text)
    {
        spin->setFocus();
        QTest::keyClick(spin, Qt::Key_A, Qt::ControlModifier);
        QTest::keyClicks(spin, text);
    }
    void openShown(SettingsDialog &dialog)
    {
        dialog.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dialog));
    }

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        QCoreApplication::setOrganizationName("MarkerLabelTests");
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, m_dir.filePath("settings"));
        ThemeManager::rememberSystemPalette();
    }
    void init() { QSettings().clear(); }

    void themeIsAppliedAndKept_data()
    {
        QTest::addColumn<int>("theme");
        QTest::addColumn<bool>("dark");
        QTest::newRow("dark") << int(Theme::Dark) << true;
        QTest::newRow("light") << int(Theme::Light) << false;
        QTest::newRow("system") << int(Theme::System) << ThemeManager::systemPrefersDark();
    }
    void themeIsAppliedAndKept()
    {
        QFETCH(int, theme);
        QFETCH(bool, dark);
        // Start from the opposite, so that the change is visible.
        ThemeManager::apply(dark ? Theme::Light : Theme::Dark);
        QCOMPARE(ThemeManager::isDark(QApplication::palette()), !dark);
        SettingsDialog dialog;
        openShown(dialog);
        dialog.findChild<QTabWidget *>("settingsTabs")->setCurrentIndex(2);
        chooseByKeys(dialog.findChild<QComboBox *>("themeCombo"), theme);
        clickOk(dialog);
        QCOMPARE(dialog.result(), int(QDialog::Accepted));
        QCOMPARE(int(AppSettings::theme()), theme);
        QCOMPARE(QSettings().value("appearance/theme").toString(),
                 AppSettings::themeKeyword(Theme(theme)));
        if (theme != int(Theme::System)) // "system" was stored already at start, so nothing changes
            QCOMPARE(ThemeManager::isDark(QApplication::palette()), dark);
        // Text stays readable: strong contrast between text and its background.
        const QPalette p = ThemeManager::palette(dark);
        QVERIFY(std::abs(p.color(QPalette::Text).lightness() -
                         p.color(QPalette::Base).lightness()) > 150);
        QVERIFY(std::abs(p.color(QPalette::WindowText).lightness() -
                         p.color(QPalette::Window).lightness()) > 150);
    }

    void cancelChangesNothing()
    {
        SettingsDialog dialog;
        openShown(dialog);
        dialog.findChild<QTabWidget *>("settingsTabs")->setCurrentIndex(1);
        chooseByKeys(dialog.findChild<QComboBox *>("passesCombo"), QStringLiteral("default"));
        QTest::keyClick(&dialog, Qt::Key_Escape);
        QCOMPARE(dialog.result(), int(QDialog::Rejected));
        QCOMPARE(AppSettings::detectorDefaults().passes, QStringLiteral("robust"));
        QVERIFY(!QSettings().contains("detector/passes"));
    }

    // Detector defaults typed into the dialog are what the window's next auto-annotation of a new
    // project uses, and the project records them.
    void detectorDefaultsReachTheNextProject()
    {
        {
            SettingsDialog dialog;
            openShown(dialog);
            dialog.findChild<QTabWidget *>("settingsTabs")->setCurrentIndex(1);
            chooseByKeys(dialog.findChild<QComboBox *>("passesCombo"), QStringLiteral("default"));
            typeInto(dialog.findChild<QSpinBox *>("minSideSpin"), "31");
            clickOk(dialog);
        }
        QCOMPARE(AppSettings::detectorDefaults().passes, QStringLiteral("default"));
        QCOMPARE(AppSettings::detectorDefaults().params.plain.minMarkerSide, 31);

        test::makeDemo(m_dir.filePath("demo"));
        QDir().mkpath(m_dir.filePath("fresh"));
        for (const char *name : {"IMG_0001.jpg", "IMG_0002.jpg"})
            QVERIFY(QFile::copy(m_dir.filePath(QStringLiteral("demo/stills/%1").arg(name)),
                                m_dir.filePath(QStringLiteral("fresh/%1").arg(name))));
        MainWindow window;
        window.show();
        QSignalSpy done(&window, &MainWindow::backgroundWorkFinished);
        QVERIFY(window.openPath(m_dir.filePath("fresh")));
        QVERIFY(done.wait(60000));
        const QJsonObject stored =
            QJsonDocument::fromJson(
                window.store()->setting("detector").value_or(QString()).toUtf8())
                .object();
        QCOMPARE(stored.value("passes").toString(), QStringLiteral("default"));
        QCOMPARE(stored.value("min_marker_side").toInt(), 31);

        // The project keeps its own settings when the defaults change later.
        AppSettings::setDetectorDefaults(DetectorConfig{});
        window.annotatePending();
        const QJsonObject again =
            QJsonDocument::fromJson(
                window.store()->setting("detector").value_or(QString()).toUtf8())
                .object();
        QCOMPARE(again.value("min_marker_side").toInt(), 31);
    }

    void keysAndRestoreDefaults()
    {
        {
            SettingsDialog dialog;
            openShown(dialog);
            auto *edit = dialog.findChild<QKeySequenceEdit *>("next");
            QVERIFY(edit);
            edit->setFocus();
            QSignalSpy finished(edit, &QKeySequenceEdit::editingFinished);
            QTest::keyClick(edit, Qt::Key_K);
            // QKeySequenceEdit finishes a sequence after a second without keys.
            QVERIFY(finished.size() == 1 || finished.wait(5000));
            clickOk(dialog);
        }
        QCOMPARE(Shortcuts::keys("next").value(0), QKeySequence("K"));
        {
            SettingsDialog dialog;
            openShown(dialog);
            QCOMPARE(dialog.findChild<QKeySequenceEdit *>("next")->keySequence(),
                     QKeySequence("K"));
            QTest::mouseClick(
                dialog.findChild<QDialogButtonBox *>()->button(QDialogButtonBox::RestoreDefaults),
                Qt::LeftButton);
            QCOMPARE(dialog.findChild<QKeySequenceEdit *>("next")->keySequence(),
                     QKeySequence("D"));
            QCOMPARE(dialog.findChild<QComboBox *>("themeCombo")->currentData().toInt(),
                     int(Theme::System));
            clickOk(dialog);
        }
        QCOMPARE(Shortcuts::keys("next").value(0), QKeySequence("D"));
    }
};

QTEST_MAIN(TestSettingsDialog)
#include "tst_settingsdialog.moc"
