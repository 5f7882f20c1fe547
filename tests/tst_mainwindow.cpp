// The window as a whole: opening projects and refusing what it must, the start screen, the
// image corpus, help, shortcuts, the layout kept, translations, progress and zoom shown.
#include "mainwindowfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestMainWindow : public QObject, protected MainWindowFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }
    void init() { setUpEach(); }
    void cleanup() { tearDownEach(); }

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

    // A project is opened by its content whatever its name; a file that is neither a project nor
    // an input is refused with the CLI's words, and no empty project appears.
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

    // Progress of the review per view and in all, and the zoom, in the status bar.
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
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
