// Choosing a bag's camera topics as a person does: the dialog lists the image topics of the bags
// (not CameraInfo or String), ticked; Space unticks one; Import starts the import of the ticked
// ones only. From the window: a dropped or opened bag with several image topics asks first, a
// bag with one imports at once; the frame tells its topic and recording time.
#include "dialogs/bagtopicdialog.h"
#include "mainwindow.h"
#include "testsupport.h"

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QListView>
#include <QPointer>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTreeWidget>

using namespace markerlabel;

namespace {
QPushButton *importButton(QDialog *dialog)
{
    for (QPushButton *b : dialog->findChildren<QPushButton *>())
        if (b->text().remove(u'&') == QLatin1String("Import"))
            return b;
    return nullptr;
}

// Ticks or unticks the row of `topic` with the keyboard.
bool pressSpaceOn(QTreeWidget *tree, const QString &topic)
{
    const QList<QTreeWidgetItem *> items =
        tree->findItems(topic, Qt::MatchExactly | Qt::MatchRecursive);
    if (items.size() != 1)
        return false;
    tree->setFocus();
    tree->setCurrentItem(items.first());
    QTest::keyClick(tree, Qt::Key_Space);
    return true;
}

bool copyFolder(const QString &from, const QString &to)
{
    if (!QDir().mkpath(to))
        return false;
    for (const QString &name : QDir(from).entryList(QDir::Files))
        if (!QFile::copy(from + u'/' + name, to + u'/' + name))
            return false;
    return true;
}
} // namespace

class TestBagTopicDialog : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;

    void showWindow(MainWindow &window)
    {
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QApplication::setActiveWindow(&window);
        QVERIFY(QTest::qWaitForWindowActive(&window));
    }

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName("MarkerLabelTests");
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, m_dir.filePath("settings"));
        MARKERLABEL_REQUIRE_ROSBAGS();
    }

    void listsImageTopicsAndReturnsTheTickedOnes()
    {
        const BagListing multi = RosBag::list(test::rosbagsDir() + "/r2_mcap_multitopic_zstd");
        const BagListing ros1 = RosBag::list(test::rosbagsDir() + "/r1_mono8_bayer_bz2.bag");
        QVERIFY2(multi.error.isEmpty() && ros1.error.isEmpty(),
                 qPrintable(multi.error + ros1.error));
        BagTopicDialog dialog({multi, ros1});
        dialog.show();
        QVERIFY(QTest::qWaitForWindowExposed(&dialog));
        auto *tree = dialog.findChild<QTreeWidget *>();
        QVERIFY(tree);
        QVERIFY(tree->findItems("/chatter", Qt::MatchExactly | Qt::MatchRecursive).isEmpty());
        QVERIFY(tree->findItems("/camera/left/camera_info", Qt::MatchExactly | Qt::MatchRecursive)
                    .isEmpty());
        QHash<QString, QStringList> chosen = dialog.chosenTopics();
        QCOMPARE(chosen.value(multi.bagPath).size(), 2);
        QCOMPARE(chosen.value(ros1.bagPath).size(), 2);

        QVERIFY(pressSpaceOn(tree, "/camera/right/image_raw/compressed"));
        chosen = dialog.chosenTopics();
        QCOMPARE(chosen.value(multi.bagPath), QStringList{"/camera/left/image_raw"});
        QPushButton *import = importButton(&dialog);
        QVERIFY(import && import->isEnabled());
        for (const char *topic :
             {"/camera/left/image_raw", "/camera/image_mono", "/camera/image_bayer"})
            QVERIFY(pressSpaceOn(tree, topic));
        QVERIFY(!import->isEnabled()); // nothing ticked: nothing to import
        QVERIFY(pressSpaceOn(tree, "/camera/image_bayer"));
        QVERIFY(import->isEnabled());
        QTest::mouseClick(import, Qt::LeftButton);
        QCOMPARE(dialog.result(), int(QDialog::Accepted));
        QCOMPARE(dialog.chosenTopics().value(ros1.bagPath), QStringList{"/camera/image_bayer"});
        QVERIFY(dialog.chosenTopics().value(multi.bagPath).isEmpty());
    }

    void theWindowAsksWhichTopicsThenImportsThem()
    {
        const QString bag = m_dir.filePath("recording");
        QVERIFY(copyFolder(test::rosbagsDir() + "/r2_mcap_multitopic_zstd", bag));
        MainWindow window;
        showWindow(window);
        QSignalSpy done(&window, &MainWindow::backgroundWorkFinished);
        QVERIFY(window.openPath(bag)); // as `markerlabel BAG` or a drop does
        QPointer<BagTopicDialog> dialog;
        QTRY_VERIFY((dialog = window.findChild<BagTopicDialog *>()) && dialog->isVisible());
        QVERIFY(
            pressSpaceOn(dialog->findChild<QTreeWidget *>(), "/camera/right/image_raw/compressed"));
        QTest::mouseClick(importButton(dialog), Qt::LeftButton);
        QVERIFY(done.wait(60000));
        QApplication::setActiveWindow(&window);
        const QList<Frame> frames = window.store()->frames();
        QCOMPARE(frames.size(), 6);
        for (const Frame &f : frames) {
            QVERIFY(f.bag);
            QCOMPARE(f.bag->topic, QString("/camera/left/image_raw"));
            QCOMPARE(f.bag->bagPath, QFileInfo(bag).absoluteFilePath());
        }
        // The frame shown tells where and when it was recorded.
        auto *info = window.findChild<QLabel *>("frameInfo");
        QVERIFY(info);
        QTRY_VERIFY(info->text().contains("camera/left/image_raw"));
        QVERIFY2(info->toolTip().contains("topic /camera/left/image_raw") &&
                     info->toolTip().contains("2023-11-15T"),
                 qPrintable(info->toolTip()));
        if (const QString shot = qEnvironmentVariable("MARKERLABEL_SCREENSHOT_BAG");
            !shot.isEmpty())
            QVERIFY(window.grab().save(shot));
        // Reviewed like any frame: Space accepts the frame shown, at once in the project.
        auto *list = window.findChild<QListView *>("frameList");
        QVERIFY(list);
        list->setCurrentIndex(window.frameModel()->index(0));
        list->setFocus();
        const qint64 shown = window.currentFrameId();
        QVERIFY(shown > 0);
        QTest::keyClick(list, Qt::Key_Space);
        QCOMPARE(window.store()->frame(shown)->reviewState, ReviewState::Reviewed);
    }

    void aBagWithOneCameraImportsAtOnce()
    {
        const QString bag = m_dir.filePath("single.mcap");
        QVERIFY(QFile::copy(test::rosbagsDir() + "/r2_mono8_lz4.mcap", bag));
        MainWindow window;
        showWindow(window);
        QSignalSpy done(&window, &MainWindow::backgroundWorkFinished);
        QVERIFY(window.openPath(bag));
        QVERIFY(done.wait(60000));
        QVERIFY(!window.findChild<BagTopicDialog *>());
        QCOMPARE(window.store()->frameCount(), 8);
        QVERIFY(window.store()->filePath().endsWith("single.mlproj"));
    }
};

QTEST_MAIN(TestBagTopicDialog)
#include "tst_bagtopicdialog.moc"
