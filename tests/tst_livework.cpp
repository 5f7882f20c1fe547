// The window while work runs and when it dies: annotating in the background with live counts,
// and a window killed while a person edits keeps every edit it reported.
#include "mainwindowfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestLiveWork : public QObject, protected MainWindowFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }
    void init() { setUpEach(); }
    void cleanup() { tearDownEach(); }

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
};

QTEST_MAIN(TestLiveWork)
#include "tst_livework.moc"
