#pragma once

// What the window's tests share: one annotated demo project (OpenCV's plain pass, so frames
// wait in the review queue), a fresh copy of it for every test, and the real window on it,
// driven with QTest key and mouse events; the project file is checked afterwards.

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

namespace markerlabel::test {

class MainWindowFixture
{
protected:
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

    void setUpOnce()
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
    void setUpEach()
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
    void tearDownEach() { m_window.reset(); }
};

} // namespace markerlabel::test
