#include "canvas/framecanvas.h"
#include "dialogs/idpicker.h"
#include "jobs/annotatejob.h"
#include "labelpanel.h"
#include "mainwindow.h"
#include "media/importer.h"
#include "review/flagwords.h"
#include "review/reviewsession.h"
#include "shortcuts.h"
#include "testsupport.h"
#include "translations.h"

#include <QAbstractItemModelTester>
#include <QApplication>
#include <QComboBox>
#include <QFile>
#include <QLabel>
#include <QLayout>
#include <QLineEdit>
#include <QListView>
#include <QListWidget>
#include <QMenu>
#include <QProcess>
#include <QProgressBar>
#include <QRandomGenerator>
#include <QRegularExpression>
#include <QSet>
#include <QSettings>
#include <QSignalSpy>
#include <QSplitter>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QToolBar>

using namespace markerlabel;

// Drives the real window with QTest key and mouse events and checks the project file afterwards.
class TestMainWindow : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_base;
    int m_copies = 0;
    std::unique_ptr<MainWindow> m_window;
    QString m_project;

    QListView *list() const { return m_window->findChild<QListView *>("frameList"); }
    QPoint onCanvas(QPointF image) const { return m_window->canvas()->mapFromScene(image); }
    // Reads the project through a second connection while the window keeps its lock: SQLite
    // readers do not need the lock file, so open the file directly.
    QList<Label> storedLabels(qint64 frameId) const { return m_window->store()->labels(frameId); }
    std::optional<Frame> storedFrame(qint64 frameId) const
    {
        return m_window->store()->frame(frameId);
    }

    int firstRowWithoutLabels(int from = 0) const
    {
        for (int row = from; row < m_window->frameModel()->rowCount(); ++row)
            if (m_window->frameModel()->frameAt(row).labelCount == 0)
                return row;
        return -1;
    }
    int firstRowWithLabels() const
    {
        for (int row = 0; row < m_window->frameModel()->rowCount(); ++row)
            if (m_window->frameModel()->frameAt(row).labelCount > 0)
                return row;
        return -1;
    }
    void goToRow(int row)
    {
        list()->setCurrentIndex(m_window->frameModel()->index(row));
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(row));
    }
    QPointF centreOf(const Label &l) const { return boundingBox(l.corners).center(); }

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QCoreApplication::setOrganizationName("MarkerLabelTests");
        // Preferences of this run only, never the person's.
        QSettings::setDefaultFormat(QSettings::IniFormat);
        QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, m_dir.filePath("settings"));
        Shortcuts::resetAll();
        test::makeDemo(m_dir.filePath("demo"));
        m_base = m_dir.filePath("base.mlproj");
        ProjectStore store;
        QVERIFY(store.open(m_base, ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QVERIFY(store.setMarkerSet(*MarkerSet::preset("rcll")));
        test::addImported(store, {m_dir.filePath("demo")});
        DetectorConfig config;
        config.markers = *MarkerSet::preset("rcll");
        // OpenCV's defaults alone leave failures behind: frames in the review queue to work with.
        config.passes = QStringLiteral("default");
        AnnotateJob job(&store, FrameDetector::create(config, nullptr),
                        store.framesToAnnotate(false), 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QVERIFY(finished.wait(60000));
    }

    // Every test works on its own copy of the annotated demo project.
    void init()
    {
        m_project = m_dir.filePath(QStringLiteral("copy%1.mlproj").arg(m_copies++));
        QVERIFY(QFile::copy(m_base, m_project));
        m_window = std::make_unique<MainWindow>();
        m_window->resize(1280, 800);
        m_window->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_window.get()));
        QApplication::setActiveWindow(m_window.get());
        QVERIFY(QTest::qWaitForWindowActive(m_window.get()));
        QVERIFY(m_window->openProject(m_project));
        list()->setFocus();
    }
    void cleanup() { m_window.reset(); }

    void opensProjectAndListsFrames()
    {
        QAbstractItemModelTester tester(m_window->frameModel(),
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        QCOMPARE(m_window->frameModel()->rowCount(), 32);
        QVERIFY(m_window->windowTitle().contains(QFileInfo(m_project).fileName()));
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(0));
    }

    void secondWindowOnSameProjectIsRefused()
    {
        MainWindow second;
        QString error;
        QVERIFY(!second.openProject(m_project, &error));
        QVERIFY(error.contains("open in another process"));
    }

    // A damaged project opens at once (its check runs on a worker), then is closed with a word,
    // its bytes untouched.
    void damagedProjectIsClosedAfterItsCheck()
    {
        const QString damaged = m_dir.filePath(QStringLiteral("damaged%1.mlproj").arg(m_copies++));
        QVERIFY(QFile::copy(m_base, damaged));
        QFile::setPermissions(damaged, QFile::ReadOwner | QFile::WriteOwner);
        QVERIFY(test::damageTablePage(damaged, "labels", true));
        const QByteArray before = test::fileHash(damaged);
        QSignalSpy closed(m_window.get(), &MainWindow::projectDamaged);
        m_window->openProject(damaged);
        QVERIFY(closed.wait(20000));
        QVERIFY(closed.first().first().toString().contains("damaged"));
        QCOMPARE(m_window->frameModel()->rowCount(), 0);
        QTest::keyClick(list(), Qt::Key_Space); // nothing to accept, nothing written
        QCOMPARE(test::fileHash(damaged), before);
    }

    // Enter in a dropdown picks its entry and nothing else: no frame is accepted behind the
    // user's back (issue 14, bug 1). Both with the list open and with the closed combo focused.
    void enterInADropdownAcceptsNothing_data()
    {
        QTest::addColumn<QString>("combo");
        QTest::addColumn<bool>("popupOpen");
        for (const char *combo : {"sortCombo", "filterCombo"})
            for (bool open : {false, true})
                QTest::addRow("%s, list %s", combo, open ? "open" : "closed") << combo << open;
    }
    void enterInADropdownAcceptsNothing()
    {
        QFETCH(QString, combo);
        QFETCH(bool, popupOpen);
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        auto *box = m_window->findChild<QComboBox *>(combo);
        QVERIFY(box);
        box->setFocus();
        QTRY_VERIFY(box->hasFocus());
        const int before = box->currentIndex();
        QWidget *target = box;
        if (popupOpen) {
            box->showPopup();
            QTRY_VERIFY(box->view()->isVisible());
            target = box->view();
        }
        QTest::keyClick(target, Qt::Key_Down);
        QTest::keyClick(target, Qt::Key_Return);
        QTest::keyClick(popupOpen ? static_cast<QWidget *>(box) : target, Qt::Key_Enter);
        QVERIFY(box->currentIndex() != before);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
    }

    // A project is opened by its content whatever its name; a file that is neither a project nor
    // an input is refused with the CLI's words, and no empty project appears (issue 14, bug 2).
    void projectOrInputIsToldByContent()
    {
        const QString renamed = m_dir.filePath(QStringLiteral("renamed%1.db").arg(m_copies++));
        QVERIFY(QFile::copy(m_base, renamed));
        QFile::setPermissions(renamed, QFile::ReadOwner | QFile::WriteOwner);
        QString error;
        QVERIFY2(m_window->openPath(renamed, &error), qPrintable(error));
        QCOMPARE(m_window->frameModel()->rowCount(), 32);
        QVERIFY(!QFileInfo::exists(QFileInfo(renamed).absolutePath() + "/" +
                                   QFileInfo(renamed).completeBaseName() + ".mlproj"));
        QVERIFY(!m_window->isBusy()); // nothing imported

        const QString notes = m_dir.filePath("notes.txt");
        test::writeBytes(notes, "shopping list");
        const QStringList recentBefore = QSettings().value("recentProjects").toStringList();
        QVERIFY(!m_window->openPath(notes, &error));
        QVERIFY2(error.contains("unsupported file type"), qPrintable(error));
        QVERIFY(!QFileInfo::exists(m_dir.filePath("notes.mlproj")));
        QCOMPARE(QSettings().value("recentProjects").toStringList(), recentBefore);
    }

    // N on a frame with labels is refused with a word; it stays as it was (issue 14, bug 5).
    void negativeWithLabelsIsRefused()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId); // refused: the view stays on the frame
        QVERIFY2(m_window->statusBar()->currentMessage().contains("before marking it negative"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        for (const Label &l : storedLabels(frameId))
            QVERIFY(l.status != LabelStatus::Rejected);
    }

    // Undo of a change to a frame outside the current filter shows that frame (the view switches
    // to all frames) and says what was undone (issue 14, bug 3).
    void undoShowsAFrameOutsideTheFilter()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        auto *filter = m_window->findChild<QComboBox *>("filterCombo"); // chosen with the keyboard
        filter->setFocus();
        filter->setCurrentIndex(filter->findData(int(FrameFilter::Negatives)) - 1);
        QTest::keyClick(filter, Qt::Key_Down);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::Negatives);
        QCOMPARE(m_window->frameModel()->rowOf(frameId), -1);
        list()->setFocus();
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::All);
        QVERIFY2(m_window->statusBar()->currentMessage().startsWith("Undone:"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QVERIFY(m_window->statusBar()->currentMessage().startsWith("Redone:"));
    }

    // One count of the review queue: after Space on a flagged frame, the window's filter count,
    // the store's summary count and the list's marker agree, and the frame's flags stay visible as
    // history (issue 14, bug 6).
    void reviewQueueCountsAgree()
    {
        int row = -1;
        for (int r = 0; r < m_window->frameModel()->rowCount() && row < 0; ++r)
            if (m_window->frameModel()->frameAt(r).flags.contains("needs_review"))
                row = r;
        QVERIFY(row >= 0);
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        const int before = m_window->store()->counts().needsReview;
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(m_window->store()->counts().needsReview, before - 1);
        QCOMPARE(m_window->store()->filterCounts()[int(FrameFilter::NeedsReview)], before - 1);
        QVERIFY(!m_window->frameModel()
                     ->index(m_window->frameModel()->rowOf(frameId))
                     .data(FrameListModel::NeedsReviewRole)
                     .toBool());
        goToRow(m_window->frameModel()->rowOf(frameId));
        auto *info = m_window->findChild<QLabel *>("frameInfo");
        // In words, needs_review left out (the reasons say it), and explained in the tooltip.
        QVERIFY2(info->text().contains("was flagged: ") && !info->text().contains("needs_review") &&
                     !info->text().contains("needs review"),
                 qPrintable(info->text()));
        const QString firstReason =
            storedFrame(frameId)->flags.filter(QRegularExpression("^(?!needs_review$)")).value(0);
        QVERIFY(info->text().contains(FlagWords::name(firstReason)));
        // The flags and labels come before the picture's size and sharpness: a narrow window
        // cuts the one-line header's end off.
        QVERIFY2(info->text().indexOf("was flagged: ") < info->text().indexOf("labels: ") &&
                     info->text().indexOf("labels: ") < info->text().indexOf("sharpness"),
                 qPrintable(info->text()));
        QVERIFY2(info->toolTip().contains(FlagWords::explanation(firstReason)),
                 qPrintable(info->toolTip()));
    }

    void spaceAcceptsAndMovesOn()
    {
        const int row = firstRowWithLabels();
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        for (const Label &l : storedLabels(frameId))
            QCOMPARE(l.status, LabelStatus::Accepted);
        QCOMPARE(list()->currentIndex().row(), row + 1);
        QTest::keyClick(list(), Qt::Key_Return);
        QCOMPARE(storedFrame(m_window->frameModel()->idAt(row + 1))->reviewState,
                 ReviewState::Reviewed);
        QCOMPARE(list()->currentIndex().row(), row + 2);
    }

    void navigationKeys()
    {
        goToRow(3);
        QTest::keyClick(list(), Qt::Key_D);
        QCOMPARE(list()->currentIndex().row(), 4);
        QTest::keyClick(list(), Qt::Key_Right);
        QCOMPARE(list()->currentIndex().row(), 5);
        QTest::keyClick(list(), Qt::Key_A);
        QTest::keyClick(list(), Qt::Key_Left);
        QCOMPARE(list()->currentIndex().row(), 3);
        // J jumps to the next frame that still needs review.
        QTest::keyClick(list(), Qt::Key_J);
        const Frame flagged = m_window->frameModel()->frameAt(list()->currentIndex().row());
        QVERIFY(list()->currentIndex().row() > 3);
        QVERIFY(flagged.flags.contains("needs_review"));
    }

    void typedDigitsCorrectTheId()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::mouseClick(m_window->canvas()->viewport(), Qt::LeftButton, {},
                          onCanvas(centreOf(label)));
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClicks(m_window->canvas()->viewport(),
                         "142"); // no longer RCLL ID starts with 142
        const Label changed = *m_window->store()->label(label.id);
        QCOMPARE(changed.markerId, 142);
        QCOMPARE(changed.classIndex, MarkerSet::preset("rcll")->classFor(142)->classIndex);
        QCOMPARE(changed.status, LabelStatus::Accepted);
        // "10" is not an ID: Enter reports it and changes nothing; Esc cancels a half-typed ID.
        QTest::keyClicks(m_window->canvas()->viewport(), "10");
        QCOMPARE(m_window->typedId(), QStringLiteral("10"));
        QTest::keyClick(m_window->canvas()->viewport(), Qt::Key_Return);
        QCOMPARE(m_window->store()->label(label.id)->markerId, 142);
        QCOMPARE(storedFrame(m_window->currentFrameId())->reviewState,
                 ReviewState::Unreviewed); // Enter did not accept
        QTest::keyClicks(m_window->canvas()->viewport(), "2");
        QTest::keyClick(m_window->canvas()->viewport(), Qt::Key_Escape);
        QVERIFY(m_window->typedId().isEmpty());
        QCOMPARE(m_window->store()->label(label.id)->markerId, 142);
    }

    void pickIdFromTheList()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::keyClick(list(), Qt::Key_Tab);
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClick(list(), Qt::Key_I);
        auto *picker = m_window->findChild<IdPicker *>();
        QVERIFY(picker);
        QTest::keyClicks(picker->findChild<QLineEdit *>("idPickerInput"), "M-SS-I");
        QTest::keyClick(picker->findChild<QLineEdit *>("idPickerInput"), Qt::Key_Return);
        QCOMPARE(m_window->store()->label(label.id)->markerId, 242);
    }

    // The picker opens beside the label, not over it, with the label's ID highlighted (issue 14,
    // item 16).
    void idPickerOpensBesideTheLabelOnItsId()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_I);
        auto *picker = m_window->findChild<IdPicker *>();
        QVERIFY(picker);
        QTRY_VERIFY(picker->isVisible());
        const QRect onView =
            m_window->canvas()->mapFromScene(boundingBox(label.corners)).boundingRect();
        const QRect box(m_window->canvas()->viewport()->mapToGlobal(onView.topLeft()),
                        onView.size());
        QVERIFY2(!picker->frameGeometry().intersects(box),
                 qPrintable(QString("picker %1,%2 %3x%4 over the box %5,%6 %7x%8")
                                .arg(picker->x())
                                .arg(picker->y())
                                .arg(picker->width())
                                .arg(picker->height())
                                .arg(box.x())
                                .arg(box.y())
                                .arg(box.width())
                                .arg(box.height())));
        auto *ids = picker->findChild<QListWidget *>("idPickerList");
        QCOMPARE(ids->currentItem()->data(Qt::UserRole).toInt(), label.markerId);
        QTest::keyClick(picker->findChild<QLineEdit *>("idPickerInput"),
                        Qt::Key_Return); // Enter keeps it
        QCOMPARE(m_window->store()->label(label.id)->markerId, label.markerId);
    }

    // The label panel lists the frame's labels; a row selected there is the canvas's selection,
    // and the review keys act on it (issue 14, item 13).
    void labelPanelSelectsAndTheKeysWork()
    {
        const int row = firstRowWithLabels();
        goToRow(row);
        QTableWidget *table = m_window->labelPanel()->table();
        QCOMPARE(table->rowCount(), int(m_window->currentLabels().size()));
        const Label label = m_window->currentLabels().last();
        const int panelRow = m_window->labelPanel()->rowOf(label.id);
        QCOMPARE(table->item(panelRow, 0)->text(), QString::number(label.markerId));
        QTest::mouseClick(table->viewport(), Qt::LeftButton, {},
                          table->visualItemRect(table->item(panelRow, 1)).center());
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClick(table, Qt::Key_R); // reject, with the focus in the panel
        QCOMPARE(m_window->store()->label(label.id)->status, LabelStatus::Rejected);
        QCOMPARE(table->item(m_window->labelPanel()->rowOf(label.id), 2)->text(),
                 QStringLiteral("rejected"));
        // Tab on the canvas moves the selection; the panel's row follows.
        m_window->canvas()->setFocus();
        QTest::keyClick(m_window->canvas(), Qt::Key_Tab);
        QCOMPARE(m_window->labelPanel()->selectedLabelId(), m_window->canvas()->selectedLabelId());
        QVERIFY(m_window->canvas()->selectedLabelId() != 0);
    }

    // Progress of the review per view and in all, and the zoom, in the status bar (item 15).
    void reviewProgressAndZoomAreShown()
    {
        auto *progress = m_window->findChild<QLabel *>("reviewProgress");
        const int total = m_window->frameModel()->rowCount();
        QTRY_COMPARE(progress->text(), QStringLiteral("Reviewed 0 of %1").arg(total));
        QTest::keyClick(list(), Qt::Key_Space);
        QTRY_COMPARE(progress->text(), QStringLiteral("Reviewed 1 of %1").arg(total));
        m_window->setFilter(FrameFilter::NeedsReview);
        const int queued = m_window->frameModel()->rowCount();
        QTRY_VERIFY2(progress->text() ==
                         QStringLiteral("Needs review: 0 of %1 reviewed · all frames: 1 of %2")
                             .arg(queued)
                             .arg(total),
                     qPrintable(progress->text()));
        auto *zoom = m_window->findChild<QLabel *>("zoomLabel");
        QVERIFY2(zoom->text().startsWith("Zoom ") && zoom->text().endsWith(" %"),
                 qPrintable(zoom->text()));
        QTest::keyClick(list(), Qt::Key_1, Qt::ControlModifier);
        QCOMPARE(zoom->text(), QStringLiteral("Zoom 100 %"));
    }

    // H says that the labels are hidden, and Space does not accept labels nobody can see (item 16).
    void hiddenLabelsAreNotAccepted()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        auto *hidden = m_window->findChild<QLabel *>("labelsHidden");
        QVERIFY(!hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_H);
        QVERIFY(hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId);
        QVERIFY2(m_window->statusBar()->currentMessage().contains("hidden"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_H);
        QVERIFY(!hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
    }

    // A marker read outside the marker set is drawn (greyed), so it does not look missed (item 14).
    void ignoredMarkersAreDrawn()
    {
        int row = -1;
        for (int r = 0; r < m_window->frameModel()->rowCount() && row < 0; ++r)
            if (!m_window->store()->ignoredMarkers(m_window->frameModel()->idAt(r)).isEmpty())
                row = r;
        QVERIFY2(row >= 0, "the demo set has foreign markers");
        goToRow(row);
        QCOMPARE(m_window->canvas()->ignoredMarkerCount(),
                 int(m_window->store()->ignoredMarkers(m_window->currentFrameId()).size()));
        auto *info = m_window->findChild<QLabel *>("frameInfo");
        QVERIFY2(info->text().contains("marker outside the set"), qPrintable(info->text()));
    }

    // A flagged frame shows where its flags found their evidence, the next frame only its own.
    // (This project was annotated with OpenCV's defaults alone, which find no such places: the
    // detection of one frame is written again with one, as the robust passes would.)
    void reviewHintsAreDrawn()
    {
        ProjectStore *store = m_window->store();
        const qint64 frameId = m_window->frameModel()->idAt(3);
        const Frame frame = *storedFrame(frameId);
        FrameDetection d;
        d.frameId = frameId;
        d.ok = true;
        d.width = frame.width;
        d.height = frame.height;
        d.sharpness = frame.sharpness;
        for (const Label &l : store->labels(frameId))
            if (l.source == LabelSource::Aruco && l.status == LabelStatus::Auto)
                d.labels.append(l);
        d.flags = {"needs_review", "marker_cut"};
        d.hints = {{"marker_cut",
                    {QPointF(600, 400), QPointF(660, 400), QPointF(660, 470), QPointF(600, 470)}}};
        QVERIFY(store->saveDetection(d));
        goToRow(4);
        QCOMPARE(m_window->canvas()->reviewHintCount(), 0);
        goToRow(3);
        QCOMPARE(m_window->canvas()->reviewHintCount(), 1);
        goToRow(4);
        QCOMPARE(m_window->canvas()->reviewHintCount(), 0);
    }

    // The toolbar's buttons are the same actions as the keys.
    void toolbarAccepts()
    {
        goToRow(0);
        const qint64 frameId = m_window->currentFrameId();
        auto *bar = m_window->findChild<QToolBar *>("mainToolBar");
        QVERIFY(bar && bar->isVisible());
        QWidget *accept = bar->widgetForAction(m_window->reviewAction("accept_next"));
        QVERIFY(accept);
        QVERIFY2(accept->toolTip().contains("Space"), qPrintable(accept->toolTip()));
        QTest::mouseClick(accept, Qt::LeftButton);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(1));
    }

    // With no project, the window offers the ways in and the recent projects with full paths.
    void startScreenOffersRecentProjects()
    {
        m_window.reset(); // the copy opened in init() is now a recent project
        m_window = std::make_unique<MainWindow>();
        m_window->show();
        auto *start = m_window->findChild<QWidget *>("startPage");
        QVERIFY(start && start->isVisible());
        QVERIFY(!m_window->canvas()->isVisible());
        auto *recent = start->findChild<QListWidget *>("startRecent");
        QVERIFY(recent->count() >= 1);
        const QString newest = QFileInfo(m_project).absoluteFilePath();
        QVERIFY2(recent->item(0)->text().contains(newest), qPrintable(recent->item(0)->text()));
        recent->setCurrentRow(0);
        recent->setFocus();
        QTest::keyClick(recent, Qt::Key_Return);
        QCOMPARE(m_window->store()->filePath(), newest);
        QVERIFY(!start->isVisible());
        QVERIFY(m_window->canvas()->isVisible());
        QVERIFY(m_window->findChild<QListView *>("frameList")->textElideMode() == Qt::ElideMiddle);
    }

    void drawANewBoxAndPickItsId()
    {
        goToRow(0);
        const qint64 frameId = m_window->currentFrameId();
        const int before = int(storedLabels(frameId).size());
        QTest::keyClick(list(), Qt::Key_W);
        QVERIFY(m_window->canvas()->drawMode());
        QWidget *viewport = m_window->canvas()->viewport();
        QTest::mousePress(viewport, Qt::LeftButton, {}, onCanvas({40, 40}));
        QTest::mouseMove(viewport, onCanvas({100, 90}));
        QTest::mouseRelease(viewport, Qt::LeftButton, {}, onCanvas({140, 130}));
        auto *picker = m_window->findChild<IdPicker *>();
        QVERIFY(picker);
        auto *input = picker->findChild<QLineEdit *>("idPickerInput");
        QTest::keyClicks(input, "231");
        QTest::keyClick(input, Qt::Key_Return);
        const QList<Label> labels = storedLabels(frameId);
        QCOMPARE(labels.size(), before + 1);
        const Label drawn = labels.last();
        QCOMPARE(drawn.markerId, 231);
        QCOMPARE(drawn.source, LabelSource::Manual);
        QVERIFY(QLineF(drawn.corners[0], QPointF(40, 40)).length() < 4);
        QVERIFY(QLineF(drawn.corners[2], QPointF(140, 130)).length() < 4);
        QCOMPARE(m_window->canvas()->selectedLabelId(), drawn.id);
    }

    // Drawn labels are quadrilaterals: a loose box around a marker, or four rough clicks, snap to
    // the marker's own corners (with its orientation); where no such marker is read, the person's
    // corners stay (issue 14, item 17).
    void drawnLabelsSnapToTheMarkersCorners()
    {
        const int row = firstRowWithLabels();
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        const Label read = m_window->currentLabels().first();
        QTest::keyClick(list(), Qt::Key_Tab);
        while (m_window->canvas()->selectedLabelId() != read.id)
            QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_Delete);
        QVERIFY(!m_window->store()->label(read.id));
        QWidget *viewport = m_window->canvas()->viewport();
        auto pickId = [&](int markerId) {
            IdPicker *picker = nullptr; // the open one: a closed picker waits for deleteLater
            for (IdPicker *p : m_window->findChildren<IdPicker *>())
                if (p->isVisible())
                    picker = p;
            QVERIFY(picker);
            auto *input = picker->findChild<QLineEdit *>("idPickerInput");
            QTest::keyClicks(input, QString::number(markerId));
            QTest::keyClick(input, Qt::Key_Return);
        };
        auto newest = [&] {
            Label last;
            for (const Label &l : storedLabels(frameId))
                if (l.id > last.id)
                    last = l;
            return last;
        };
        auto worstError = [](const Corners &a, const Corners &b) {
            double worst = 0;
            for (int i = 0; i < 4; ++i)
                worst = std::max(worst, QLineF(a[i], b[i]).length());
            return worst;
        };
        // A loose box, 15 px out on every side.
        const QRectF box = boundingBox(read.corners).adjusted(-15, -15, 15, 15);
        QTest::keyClick(list(), Qt::Key_W);
        QTest::mousePress(viewport, Qt::LeftButton, {}, onCanvas(box.topLeft()));
        QTest::mouseMove(viewport, onCanvas(box.center()));
        QTest::mouseRelease(viewport, Qt::LeftButton, {}, onCanvas(box.bottomRight()));
        pickId(read.markerId);
        Label snapped = newest();
        QCOMPARE(snapped.markerId, read.markerId);
        QCOMPARE(snapped.source, LabelSource::Manual);
        QVERIFY2(worstError(snapped.corners, read.corners) < 2.5,
                 qPrintable(QString::number(worstError(snapped.corners, read.corners))));
        QVERIFY2(m_window->statusBar()->currentMessage().contains("snapped"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        // Four rough clicks in the printed order, 4 px off each corner, after undoing the box.
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QTest::keyClick(list(), Qt::Key_Q);
        QVERIFY(m_window->canvas()->cornerMode());
        for (const QPointF &c : read.corners)
            QTest::mouseClick(viewport, Qt::LeftButton, {}, onCanvas(c + QPointF(4, -4)));
        QVERIFY(!m_window->canvas()->cornerMode());
        pickId(read.markerId);
        snapped = newest();
        QVERIFY2(worstError(snapped.corners, read.corners) < 2.5,
                 qPrintable(QString::number(worstError(snapped.corners, read.corners))));
        // Four clicks on the background: kept as clicked, in the order clicked.
        const Corners clicked{QPointF(30, 30), QPointF(90, 34), QPointF(88, 92), QPointF(28, 88)};
        QTest::keyClick(list(), Qt::Key_Q);
        for (const QPointF &c : clicked)
            QTest::mouseClick(viewport, Qt::LeftButton, {}, onCanvas(c));
        pickId(101);
        const Label kept = newest();
        QCOMPARE(kept.markerId, 101);
        QVERIFY2(worstError(kept.corners, clicked) < 2,
                 qPrintable(QString::number(worstError(kept.corners, clicked))));
        QVERIFY2(m_window->statusBar()->currentMessage().contains("your corners"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        // Esc leaves the corner mode with nothing added.
        const int before = int(storedLabels(frameId).size());
        QTest::keyClick(list(), Qt::Key_Q);
        QTest::mouseClick(viewport, Qt::LeftButton, {}, onCanvas({200, 200}));
        QTest::keyClick(list(), Qt::Key_Escape);
        QVERIFY(!m_window->canvas()->cornerMode());
        QCOMPARE(int(storedLabels(frameId).size()), before);
    }

    void dragMovesALabel()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QWidget *viewport = m_window->canvas()->viewport();
        const QPointF from = centreOf(label);
        QTest::mousePress(viewport, Qt::LeftButton, {}, onCanvas(from));
        QTest::mouseMove(viewport, onCanvas(from + QPointF(20, 10)));
        QTest::mouseMove(viewport, onCanvas(from + QPointF(40, 20)));
        QTest::mouseRelease(viewport, Qt::LeftButton, {}, onCanvas(from + QPointF(40, 20)));
        const Label moved = *m_window->store()->label(label.id);
        QVERIFY(QLineF(moved.corners[0], label.corners[0] + QPointF(40, 20)).length() < 4);
        QVERIFY(QLineF(moved.box.topLeft(), label.box.topLeft() + QPointF(40, 20)).length() < 4);
        QCOMPARE(moved.status, LabelStatus::Accepted);
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QVERIFY(QLineF(m_window->store()->label(label.id)->corners[0], label.corners[0]).length() <
                0.01);
    }

    void deleteRejectAndUndo()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        const QList<Label> labels = storedLabels(frameId);
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_Delete);
        QCOMPARE(storedLabels(frameId).size(), labels.size() - 1);
        QVERIFY2(
            m_window->statusBar()->currentMessage().startsWith("Deleted label"), // issue 14, bug 10
            qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedLabels(frameId).size(), labels.size());
        QVERIFY(m_window->statusBar()->currentMessage().startsWith("Undone:"));
        QCOMPARE(storedLabels(frameId).first().id, labels.first().id);
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_R);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Rejected);
        QTest::keyClick(list(), Qt::Key_Z,
                        Qt::ControlModifier | Qt::ShiftModifier); // nothing to redo
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Auto);
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Rejected);
    }

    void undoWalksBackAcrossFrames()
    {
        goToRow(0);
        const qint64 first = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        goToRow(firstRowWithoutLabels(1)); // a negative has no labels
        const qint64 second = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(second)->reviewState, ReviewState::Negative);
        goToRow(10);
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(second)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), second); // undo shows what it changed
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(first)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), first);
    }

    void negativeExcludeAndSuggestions()
    {
        const int row = firstRowWithoutLabels();
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        // X and N are verdicts on the frame: like Space they move on to the next one.
        QTest::keyClick(list(), Qt::Key_X);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Excluded);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(row + 1));
        goToRow(row);
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Negative);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(row + 1));
        goToRow(row);
        Label suggestion;
        suggestion.frameId = frameId;
        suggestion.markerId = 101;
        suggestion.classIndex = 0;
        suggestion.corners = {QPointF(10, 10), QPointF(60, 10), QPointF(60, 60), QPointF(10, 60)};
        suggestion.source = LabelSource::Propagated;
        suggestion.status = LabelStatus::Suggested;
        const qint64 id = m_window->store()->insertLabel(suggestion);
        QTest::keyClick(list(), Qt::Key_Y);
        QCOMPARE(m_window->store()->label(id)->status, LabelStatus::Accepted);
    }

    void filtersShowCountsAndHardExamples()
    {
        auto *filter = m_window->findChild<QComboBox *>("filterCombo");
        const QList<int> counts = m_window->store()->filterCounts();
        const int needsReview = filter->findData(int(FrameFilter::NeedsReview));
        QTRY_VERIFY(
            filter->itemText(needsReview)
                .contains(QStringLiteral("(%1)").arg(counts[int(FrameFilter::NeedsReview)])));
        // Choose "Needs review" with the keyboard, as a person would.
        filter->setFocus();
        filter->setCurrentIndex(0);
        QTest::keyClick(filter, Qt::Key_Down);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::NeedsReview);
        QCOMPARE(m_window->frameModel()->rowCount(), counts[int(FrameFilter::NeedsReview)]);
        // Accepting a flagged frame updates the count shown (after a short coalescing delay).
        list()->setFocus();
        QTest::keyClick(list(), Qt::Key_Space);
        QTRY_VERIFY(
            filter->itemText(needsReview)
                .contains(QStringLiteral("(%1)").arg(counts[int(FrameFilter::NeedsReview)] - 1)));
        QTest::keyClick(list(), Qt::Key_E);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::HardExamples);
        QCOMPARE(m_window->frameModel()->frameSort(), FrameSort::Sharpness);
        for (int row = 1; row < m_window->frameModel()->rowCount(); ++row)
            QVERIFY(m_window->frameModel()->frameAt(row).sharpness >=
                    m_window->frameModel()->frameAt(row - 1).sharpness);
    }

    void helpOverlayListsTheKeys()
    {
        QWidget *overlay = m_window->findChild<QWidget *>("helpOverlay");
        QVERIFY(overlay && !overlay->isVisible());
        QTest::keyClick(list(), Qt::Key_F1);
        QVERIFY(overlay->isVisible());
        QTest::keyClick(overlay, Qt::Key_Escape);
        QVERIFY(!overlay->isVisible());
    }

    void shortcutsAreConfigurable()
    {
        Shortcuts::setKeys("next", {QKeySequence("K")});
        m_window.reset();
        QFile::remove(m_project);
        init();
        goToRow(1);
        QTest::keyClick(list(), Qt::Key_K);
        QCOMPARE(list()->currentIndex().row(), 2);
        QTest::keyClick(list(), Qt::Key_D); // the old key no longer moves
        QCOMPARE(list()->currentIndex().row(), 2);
        Shortcuts::resetAll();
    }

    void annotatesAFolderInTheBackground()
    {
        m_window.reset();
        m_window = std::make_unique<MainWindow>();
        m_window->show();
        QSignalSpy done(m_window.get(), &MainWindow::backgroundWorkFinished);
        QDir().mkpath(m_dir.filePath("fresh"));
        for (const char *name :
             {"stills/IMG_0001.jpg", "stills/IMG_0002.jpg", "stills/IMG_0003.jpg"})
            QFile::copy(QDir(m_dir.filePath("demo")).filePath(name),
                        m_dir.filePath("fresh/") + QFileInfo(name).fileName());
        QVERIFY(m_window->openPath(m_dir.filePath("fresh")));
        QVERIFY(m_window->isBusy());
        QVERIFY(m_window->findChild<QProgressBar *>("progress")->isVisible());
        QVERIFY(done.wait(60000));
        QVERIFY(!m_window->isBusy());
        QVERIFY(QFile::exists(m_dir.filePath("fresh.mlproj")));
        QCOMPARE(m_window->frameModel()->rowCount(), 3);
        QCOMPARE(m_window->store()->counts().done, 3);
        QVERIFY(m_window->store()->counts().labels > 0);
    }

    // While a folder is annotated the window already shows what exists: the first frame, rows
    // that say they are not annotated yet (not "(0)"), each batch's counts as it is saved.
    void countsAndTheFrameAreLiveWhileAnnotating()
    {
        m_window.reset();
        m_window = std::make_unique<MainWindow>();
        m_window->show();
        FrameListModel *model = m_window->frameModel();
        QSignalSpy done(m_window.get(), &MainWindow::backgroundWorkFinished);
        qint64 shownAtStart = 0;
        QString pendingRow, headerAtStart, annotatedRow, expectedRow, statusDuring;
        connect(m_window.get(), &MainWindow::framesAnnotated, this, [&](int annotated, int total) {
            if (annotated == 0) {
                shownAtStart = m_window->currentFrameId();
                pendingRow = model->index(0).data().toString();
                headerAtStart = m_window->findChild<QLabel *>("frameInfo")->text();
                return;
            }
            if (annotated == total || !annotatedRow.isEmpty())
                return;
            statusDuring = m_window->statusBar()->currentMessage();
            const std::optional<Frame> first = m_window->store()->frame(model->idAt(0));
            QVERIFY(first);
            if (first->detectState == DetectState::Pending)
                return;
            annotatedRow = model->index(0).data().toString();
            expectedRow = QStringLiteral("%1  (%2)")
                              .arg(first->displayName)
                              .arg(m_window->store()->labels(first->id).size());
        });
        QVERIFY(m_window->openPath(m_dir.filePath("demo")));
        QVERIFY(done.wait(120000));
        QCOMPARE(shownAtStart, model->idAt(0));
        QVERIFY2(pendingRow.endsWith(QStringLiteral("(…)")), qPrintable(pendingRow));
        QVERIFY2(headerAtStart.contains("not annotated yet"), qPrintable(headerAtStart));
        QVERIFY2(!annotatedRow.isEmpty(), "no batch before the last one annotated the first frame");
        QCOMPARE(annotatedRow, expectedRow);
        QVERIFY2(statusDuring.contains(QStringLiteral("of %1 frames").arg(model->rowCount())),
                 qPrintable(statusDuring));
        QTRY_VERIFY(m_window->findChild<QComboBox *>("filterCombo")
                        ->itemText(0)
                        .endsWith(QStringLiteral("(%1)").arg(model->rowCount())));
        QVERIFY(!m_window->findChild<QLabel *>("frameInfo")->text().contains("not annotated yet"));
    }

    // The image corpus in the window: imported and annotated in the background, then every frame
    // shown with D; a file that cannot be read says so with its name instead of an image, and the
    // readable ones show their label.
    void imageCorpusIsShown()
    {
        m_window.reset();
        const QList<test::CorpusFile> corpus = test::writeImageCorpus(m_dir.filePath("corpus"));
        m_window = std::make_unique<MainWindow>();
        m_window->show();
        QSignalSpy done(m_window.get(), &MainWindow::backgroundWorkFinished);
        QVERIFY(m_window->openPath(m_dir.filePath("corpus")));
        QVERIFY(done.wait(60000));
        int expectedFrames = 0;
        for (const test::CorpusFile &f : corpus)
            expectedFrames +=
                f.name != QLatin1String("dangling.jpg") ? 1 : 0; // a broken link is no frame
        QCOMPARE(m_window->frameModel()->rowCount(), expectedFrames);
        auto *info = m_window->findChild<QLabel *>("frameInfo");
        list()->setFocus();
        goToRow(0);
        QSet<QString> seen;
        for (int row = 0; row < m_window->frameModel()->rowCount(); ++row) {
            if (row > 0)
                QTest::keyClick(list(), Qt::Key_D);
            QCOMPARE(list()->currentIndex().row(), row);
            const Frame frame = m_window->frameModel()->frameAt(row);
            const auto f =
                std::find_if(corpus.begin(), corpus.end(), [&](const test::CorpusFile &c) {
                    return c.name == frame.displayName;
                });
            QVERIFY2(f != corpus.end(), qPrintable(frame.displayName));
            seen.insert(f->name);
            if (f->readable) {
                QCOMPARE(m_window->currentLabels().size(), f->markerId >= 0 ? 1 : 0);
                if (f->markerId >= 0)
                    QCOMPARE(m_window->currentLabels()[0].markerId, f->markerId);
            } else {
                QVERIFY(m_window->currentLabels().isEmpty());
                QVERIFY2(info->text().contains(frame.displayName) &&
                             info->text().size() > frame.displayName.size() + 4,
                         qPrintable(info->text()));
            }
        }
        QCOMPARE(seen.size(), expectedFrames);
    }

    // The window in a child process reviews frame after frame with keys and is killed with SIGKILL
    // at a random moment, several times: the project opens, passes its integrity check, and every
    // edit the window reported before the kill is in it.
    void killedWhileEditingKeepsEveryEdit()
    {
        QRandomGenerator rng(7);
        for (int round = 0; round < 3; ++round) {
            const QString project = m_dir.filePath(QStringLiteral("killed%1.mlproj").arg(round));
            QVERIFY(QFile::copy(m_base, project));
            QProcess worker;
            worker.setProcessChannelMode(QProcess::SeparateChannels);
            QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
            env.insert("QT_QPA_PLATFORM", "offscreen");
            worker.setProcessEnvironment(env);
            worker.start(QStringLiteral(MARKERLABEL_GUI_EDIT_WORKER), {project});
            QVERIFY(worker.waitForStarted());
            QByteArray out;
            while (!out.contains("ready\n") && worker.waitForReadyRead(20000))
                out += worker.readAllStandardOutput();
            QVERIFY2(out.contains("ready\n"), worker.readAllStandardError().constData());
            // At least a few edits, then a random moment (the sanitizer build is several times
            // slower).
            while (out.count('\n') < 4 && worker.waitForReadyRead(20000))
                out += worker.readAllStandardOutput();
            QTest::qWait(int(rng.bounded(0, 400)));
            worker.kill(); // SIGKILL; a no-op if it already exited (never kill(0, ...): the whole
                           // group)
            worker.waitForFinished();
            out += worker.readAllStandardOutput();

            QHash<qint64, QString> reported; // the last state reported for each frame
            QList<qint64> order;             // the frames in the order their edits were reported
            for (const QByteArray &line : out.split('\n')) {
                const QList<QByteArray> parts = line.split(' ');
                if (parts.size() == 2) {
                    reported.insert(parts[0].toLongLong(), QString::fromLatin1(parts[1]));
                    order.append(parts[0].toLongLong());
                }
            }
            // The kill may fall after an edit was saved and before it was reported: in the second
            // round that edit overwrites an earlier report of its frame, the one the walk reaches
            // after the last reported frame (or the first, where the walk starts again).
            QSet<qint64> inFlight;
            if (!order.isEmpty()) {
                inFlight.insert(order.first());
                const qsizetype before = order.lastIndexOf(order.last(), order.size() - 2);
                if (before >= 0 && before + 1 < order.size())
                    inFlight.insert(order[before + 1]);
            }
            QVERIFY2(reported.size() >= 3,
                     qPrintable(QStringLiteral("round %1: only %2 edits before the kill")
                                    .arg(round)
                                    .arg(reported.size())));
            ProjectStore store;
            QString error;
            QVERIFY2(store.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                     qPrintable(error));
            QVERIFY2(store.integrityCheck(&error), qPrintable(error));
            int overwritten = 0;
            for (auto it = reported.cbegin(); it != reported.cend(); ++it) {
                const std::optional<Frame> frame = store.frame(it.key());
                QVERIFY(frame);
                if (keyword(frame->reviewState) == it.value())
                    continue;
                QVERIFY2(inFlight.contains(it.key()) && ++overwritten == 1,
                         qPrintable(QStringLiteral("round %1: frame %2 is %3, reported %4")
                                        .arg(round)
                                        .arg(it.key())
                                        .arg(keyword(frame->reviewState), it.value())));
            }
        }
    }

    // Size, splitter and toolbars come back as they were when the last window closed.
    void windowLayoutIsRestored()
    {
        m_window->resize(1000, 700);
        auto *splitter = m_window->findChild<QSplitter *>("splitter");
        QVERIFY(splitter);
        QTRY_COMPARE(m_window->width(), 1000);
        // Laid out at the new size, beside the docks, as a person drags the splitter.
        m_window->layout()->activate();
        splitter->setSizes({320, 400});
        const QList<int> sizes = splitter->sizes();
        m_window->close();
        m_window.reset();
        MainWindow again;
        again.show();
        QVERIFY(QTest::qWaitForWindowExposed(&again));
        QCOMPARE(again.size(), QSize(1000, 700));
        QCOMPARE(again.findChild<QSplitter *>("splitter")->sizes(), sizes);
    }

    // The window's texts go through tr(): with the German translation installed, menus, filters
    // and review commands are German; without one, English.
    void textsAreTranslated()
    {
        QVERIFY(installTranslations(QLocale(QLocale::German, QLocale::Germany)));
        {
            MainWindow german;
            QCOMPARE(german.findChild<QMenu *>("menuFile")->title(), QStringLiteral("&Datei"));
            QVERIFY(german.findChild<QComboBox *>("filterCombo")
                        ->itemText(0)
                        .startsWith(QStringLiteral("Alle Bilder")));
            QCOMPARE(german.reviewAction("next")->text(), QStringLiteral("Nächstes Bild"));
        }
        QVERIFY(!installTranslations(QLocale(QLocale::English, QLocale::UnitedStates)));
        MainWindow english;
        QCOMPARE(english.findChild<QMenu *>("menuFile")->title(), QStringLiteral("&File"));
    }

    void boxesAreDrawnWhereTheLabelsAre()
    {
        goToRow(firstRowWithLabels());
        FrameCanvas *canvas = m_window->canvas();
        QApplication::processEvents();
        const QImage withLabels = canvas->viewport()->grab().toImage();
        canvas->setLabelsVisible(false);
        const QImage imageOnly = canvas->viewport()->grab().toImage();
        canvas->setLabelsVisible(true);
        QCOMPARE(withLabels.size(), imageOnly.size());
        const QTransform toView = canvas->viewportTransform();
        QList<QRectF> labelAreas;
        for (const Label &l : m_window->currentLabels())
            labelAreas << toView.mapRect(l.box).adjusted(-8, -40, 60,
                                                         8); // the ID tag starts above the box
        QVERIFY(!labelAreas.isEmpty());
        const QColor autoColour = FrameCanvas::colourFor(Label{});
        int changedNear = 0, changedElsewhere = 0, autoColoured = 0;
        for (int y = 0; y < withLabels.height(); ++y) {
            for (int x = 0; x < withLabels.width(); ++x) {
                if (withLabels.pixel(x, y) == imageOnly.pixel(x, y))
                    continue;
                bool near = false;
                for (const QRectF &r : labelAreas)
                    near |= r.contains(QPointF(x, y));
                (near ? changedNear : changedElsewhere)++;
                const QColor c = withLabels.pixelColor(x, y);
                if (std::abs(c.red() - autoColour.red()) +
                        std::abs(c.green() - autoColour.green()) +
                        std::abs(c.blue() - autoColour.blue()) <
                    30)
                    ++autoColoured;
            }
        }
        QVERIFY2(changedNear > 200, qPrintable(QString::number(changedNear)));
        QVERIFY2(changedElsewhere < changedNear / 20,
                 qPrintable(QStringLiteral("%1 vs %2").arg(changedElsewhere).arg(changedNear)));
        QVERIFY2(autoColoured > 100, qPrintable(QString::number(autoColoured)));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
