// "Assist with Model…" as a person uses it: the menu opens the dialog, a model path is typed,
// Run starts the job in the background, the proposals show up in the "Model suggestions" view
// with their confidence on the frame, and Y accepts them.
#include "canvas/framecanvas.h"
#include "dialogs/assistdialog.h"
#include "exportfixture.h"
#include "mainwindow.h"
#include "testsupport.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGraphicsItem>
#include <QLineEdit>
#include <QListView>
#include <QPointer>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
const QString kTinyModel = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");

QPushButton *runButton(AssistDialog *dialog)
{
    for (QPushButton *b : dialog->findChildren<QPushButton *>())
        if (b->text().remove(u'&') == QLatin1String("Run"))
            return b;
    return nullptr;
}
} // namespace

class TestAssistDialog : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName("MarkerLabelTests");
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, m_dir.filePath("settings"));
    }

    void runsOnlyWithAModelAndRemembersTheChoice()
    {
        AssistDialog dialog;
        QPushButton *run = runButton(&dialog);
        QVERIFY(run);
        auto *path = dialog.findChild<QLineEdit *>("modelPath");
        path->clear();
        QVERIFY(!run->isEnabled());
        QTest::keyClicks(path, m_dir.filePath("no-such-model.onnx"));
        QVERIFY(!run->isEnabled()); // only an existing file
        path->clear();
        QTest::keyClicks(path, kTinyModel);
        QVERIFY(run->isEnabled());
        auto *confidence = dialog.findChild<QDoubleSpinBox *>("confidence");
        confidence->setValue(0.7);
        dialog.findChild<QCheckBox *>("verifiedOnly")->setChecked(true);
        QTest::mouseClick(run, Qt::LeftButton);
        QCOMPARE(dialog.result(), int(QDialog::Accepted));
        QCOMPARE(dialog.request().model, kTinyModel);
        QCOMPARE(dialog.request().confidence, 0.7);
        QVERIFY(dialog.request().verifiedOnly);
        AssistDialog again;
        QCOMPARE(again.request().model, kTinyModel);
        QCOMPARE(again.request().confidence, 0.7);
        QVERIFY(again.request().verifiedOnly);
        again.findChild<QCheckBox *>("verifiedOnly")->setChecked(false);
        QTest::mouseClick(runButton(&again), Qt::LeftButton);
    }

    void proposalsAreReviewedInTheWindow()
    {
        QTemporaryDir dir;
        {
            ProjectStore store;
            QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        }
        MainWindow window;
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QApplication::setActiveWindow(&window);
        QVERIFY(QTest::qWaitForWindowActive(&window));
        QVERIFY(window.openProject(dir.filePath("p.mlproj")));
        auto *action = window.findChild<QAction *>("actionAssist");
        QVERIFY(action);
        action->trigger();
        const QPointer<AssistDialog> dialog = window.findChild<AssistDialog *>();
        QVERIFY(dialog && dialog->isVisible());
        auto *path = dialog->findChild<QLineEdit *>("modelPath");
        path->clear();
        QTest::keyClicks(path, kTinyModel);
        auto *frames = dialog->findChild<QComboBox *>("frames");
        frames->setCurrentIndex(frames->findData(int(AssistFrames::All)));
        dialog->findChild<QDoubleSpinBox *>("confidence")->setValue(0.5);
        QSignalSpy done(&window, &MainWindow::backgroundWorkFinished);
        QTest::mouseClick(runButton(dialog), Qt::LeftButton);
        QVERIFY(window.isBusy()); // in the background: the window answers meanwhile
        QVERIFY(done.wait(60000));
        QVERIFY(!dialog || !dialog->isVisible());
        QApplication::setActiveWindow(&window); // offscreen gives it back by hand
        QVERIFY(QTest::qWaitForWindowActive(&window));

        const QList<int> counts = window.store()->filterCounts();
        const int proposed = counts[int(FrameFilter::ModelSuggestions)];
        QVERIFY(proposed > 0);
        auto *filter = window.findChild<QComboBox *>("filterCombo");
        const int entry = filter->findData(int(FrameFilter::ModelSuggestions));
        QVERIFY(entry >= 0);
        QTRY_VERIFY(filter->itemText(entry).contains(QStringLiteral("(%1)").arg(proposed)));
        // The last view, chosen with the keyboard as a person would.
        filter->setFocus();
        filter->setCurrentIndex(entry - 1);
        QTest::keyClick(filter, Qt::Key_Down);
        QCOMPARE(window.frameModel()->filter(), FrameFilter::ModelSuggestions);
        QCOMPARE(window.frameModel()->rowCount(), proposed);
        auto *list = window.findChild<QListView *>("frameList");
        list->setCurrentIndex(window.frameModel()->index(0));
        list->setFocus();
        const qint64 frameId = window.currentFrameId();
        QVERIFY(frameId > 0);

        // The proposal on the frame says it is the model's, and how sure it is.
        QStringList tips;
        for (QGraphicsItem *item : window.canvas()->scene()->items())
            if (item->toolTip().contains(QLatin1String("tiny_yolo.onnx")))
                tips << item->toolTip();
        QCOMPARE(tips.size(), 1);
        // MARKERLABEL_SCREENSHOT_ASSIST=docs/images/assist.png renders the user guide's picture.
        if (const QString shot = qEnvironmentVariable("MARKERLABEL_SCREENSHOT_ASSIST");
            !shot.isEmpty())
            QVERIFY(window.grab().save(shot));
        QVERIFY2(tips.first().contains(QLatin1String("confidence 0.90")), qPrintable(tips.first()));

        QTest::keyClick(list, Qt::Key_Y);
        for (const Label &l : window.store()->labels(frameId))
            if (l.source == LabelSource::Model)
                QCOMPARE(l.status, LabelStatus::Accepted);
        QCOMPARE(window.store()->filterCounts()[int(FrameFilter::ModelSuggestions)], proposed - 1);
    }
};

QTEST_MAIN(TestAssistDialog)
#include "tst_assistdialog.moc"
