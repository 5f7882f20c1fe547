// Drawing on the canvas: labels, ignored markers and the flags' evidence where they are, a new
// box drawn and given its ID, corners that snap to the marker, a label dragged.
#include "mainwindowfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestDrawing : public QObject, protected MainWindowFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }
    void init() { setUpEach(); }
    void cleanup() { tearDownEach(); }

    // A marker read outside the marker set is drawn (greyed), so it does not look missed.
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
    // corners stay.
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

QTEST_MAIN(TestDrawing)
#include "tst_drawing.moc"
