#include "canvas/framecanvas.h"
#include "jobs/annotatejob.h"
#include "mainwindow.h"
#include "media/importer.h"
#include "testsupport.h"

#include <QAbstractItemModelTester>
#include <QApplication>
#include <QGraphicsPolygonItem>
#include <QListView>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestMainWindow : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_project;

private slots:
    void initTestCase()
    {
        test::makeDemo(m_dir.filePath("demo"));
        m_project = m_dir.filePath("demo.mlproj");
        ProjectStore store;
        QVERIFY(store.open(m_project, ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QVERIFY(store.setMarkerSet(*MarkerSet::preset("rcll")));
        store.addFrames(Importer({}).collect({m_dir.filePath("demo")}).frames);
        DetectorConfig config;
        config.markers = *MarkerSet::preset("rcll");
        AnnotateJob job(&store, FrameDetector::create(config, nullptr), store.framesToAnnotate(false), 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QVERIFY(finished.wait(60000));
    }

    void opensProjectAndListsFrames()
    {
        MainWindow window;
        QAbstractItemModelTester tester(window.frameModel(), QAbstractItemModelTester::FailureReportingMode::QtTest);
        QVERIFY(window.openProject(m_project));
        QCOMPARE(window.frameModel()->rowCount(), 32);
        QVERIFY(window.windowTitle().contains("demo.mlproj"));
        QVERIFY(window.currentFrameId() > 0);
    }

    void secondWindowOnSameProjectIsRefused()
    {
        MainWindow first, second;
        QVERIFY(first.openProject(m_project));
        QString error;
        QVERIFY(!second.openProject(m_project, &error));
        QVERIFY(error.contains("open in another process"));
    }

    void arrowKeysMoveThroughFramesAndBoxesAreDrawn()
    {
        MainWindow window;
        window.resize(1280, 800);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QVERIFY(window.openProject(m_project));
        auto *list = window.findChild<QListView *>("frameList");
        QVERIFY(list);
        list->setFocus();
        // Walk down with the keyboard to the first frame that has labels.
        int row = 0;
        while (window.frameModel()->frameAt(row).labelCount == 0) {
            QTest::keyClick(list, Qt::Key_Down);
            ++row;
            QVERIFY(row < window.frameModel()->rowCount());
        }
        QCOMPARE(list->currentIndex().row(), row);
        QCOMPARE(window.currentFrameId(), window.frameModel()->frameAt(row).id);

        // The overlay must change pixels where the labels are, and (almost) nowhere else.
        FrameCanvas *canvas = window.canvas();
        QApplication::processEvents();
        const QImage withLabels = canvas->viewport()->grab().toImage();
        canvas->setLabelsVisible(false);
        const QImage imageOnly = canvas->viewport()->grab().toImage();
        canvas->setLabelsVisible(true);
        QCOMPARE(withLabels.size(), imageOnly.size());
        const QTransform toView = canvas->viewportTransform();
        QList<QRectF> labelAreas;
        for (const Label &l : window.currentLabels())
            labelAreas << toView.mapRect(l.box).adjusted(-8, -40, 8, 8); // the ID text starts above the box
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
                if (std::abs(c.red() - autoColour.red()) + std::abs(c.green() - autoColour.green())
                        + std::abs(c.blue() - autoColour.blue()) < 30)
                    ++autoColoured;
            }
        }
        QVERIFY2(changedNear > 200, qPrintable(QString::number(changedNear)));
        QVERIFY2(changedElsewhere < changedNear / 20, qPrintable(QStringLiteral("%1 vs %2").arg(changedElsewhere).arg(changedNear)));
        QVERIFY2(autoColoured > 100, qPrintable(QString::number(autoColoured)));
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT"))
            window.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT"));
    }
};

QTEST_MAIN(TestMainWindow)
#include "tst_mainwindow.moc"
