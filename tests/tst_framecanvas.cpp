#include "canvas/framecanvas.h"
#include "review/flagwords.h"

#include <QGraphicsSimpleTextItem>

#include <QSignalSpy>
#include <QTest>
#include <QToolTip>

using namespace markerlabel;

namespace {
Label square(qint64 id, int markerId, QPointF topLeft, double side)
{
    Label l;
    l.id = id;
    l.markerId = markerId;
    l.corners = {topLeft, topLeft + QPointF(side, 0), topLeft + QPointF(side, side),
                 topLeft + QPointF(0, side)};
    l.box = boundingBox(l.corners);
    return l;
}
} // namespace

class TestFrameCanvas : public QObject
{
    Q_OBJECT
private:
    std::unique_ptr<FrameCanvas> m_canvas;
    QPoint viewPoint(QPointF image) const { return m_canvas->mapFromScene(image); }

private slots:
    void init()
    {
        m_canvas = std::make_unique<FrameCanvas>();
        m_canvas->resize(640, 360 + 4);
        m_canvas->show();
        QVERIFY(QTest::qWaitForWindowExposed(m_canvas.get()));
        QImage image(1280, 720, QImage::Format_RGB32);
        image.fill(Qt::gray);
        m_canvas->showFrame(image,
                            {square(1, 101, {100, 100}, 200), square(2, 102, {700, 300}, 150)},
                            *MarkerSet::preset("rcll"));
    }

    // Hovering a label tells its ID, status and which detector passes read it.
    void tooltipNamesThePasses()
    {
        Label read = square(3, 203, {300, 420}, 120);
        read.source = LabelSource::Aruco;
        read.status = LabelStatus::Suggested;
        read.pass = QStringLiteral("deblurred_half+deblurred_quarter");
        QImage image(1280, 720, QImage::Format_RGB32);
        image.fill(Qt::gray);
        m_canvas->showFrame(image, {read}, *MarkerSet::preset("rcll"));
        const QPoint at = viewPoint({360, 480});
        QHelpEvent help(QEvent::ToolTip, at, m_canvas->viewport()->mapToGlobal(at));
        QApplication::sendEvent(m_canvas->viewport(), &help);
        QTRY_VERIFY(QToolTip::isVisible());
        const QString text = QToolTip::text();
        QVERIFY2(text.contains("203") && text.contains("suggested") &&
                     text.contains("deblurred_half, deblurred_quarter"),
                 qPrintable(text));
        QToolTip::hideText();
    }

    void fitsAndZoomsAtTheCursor()
    {
        QVERIFY(std::abs(m_canvas->zoom() - 0.5) < 0.05);
        const QPointF under(700, 300);
        const QPoint at = viewPoint(under);
        QWheelEvent wheel(at, m_canvas->viewport()->mapToGlobal(at), QPoint(), QPoint(0, 240),
                          Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
        QApplication::sendEvent(m_canvas->viewport(), &wheel);
        QVERIFY(m_canvas->zoom() > 0.6);
        // The point under the cursor stays under the cursor.
        QVERIFY(QLineF(m_canvas->mapToScene(at), under).length() < 4);
        m_canvas->zoomActualSize();
        QCOMPARE(m_canvas->zoom(), 1.0);
        m_canvas->fitToWindow();
        QVERIFY(std::abs(m_canvas->zoom() - 0.5) < 0.05);
    }

    void clickSelectsTabCycles()
    {
        QSignalSpy selected(m_canvas.get(), &FrameCanvas::selectionChanged);
        QTest::mouseClick(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({200, 200}));
        QCOMPARE(m_canvas->selectedLabelId(), 1);
        m_canvas->selectNextLabel();
        QCOMPARE(m_canvas->selectedLabelId(), 2);
        m_canvas->selectNextLabel();
        QCOMPARE(m_canvas->selectedLabelId(), 1);
        QTest::mouseClick(m_canvas->viewport(), Qt::LeftButton, {},
                          viewPoint({1100, 100})); // background
        QCOMPARE(m_canvas->selectedLabelId(), 0);
        QVERIFY(selected.size() >= 3);
    }

    void dragMovesTheWholeLabel()
    {
        QSignalSpy moved(m_canvas.get(), &FrameCanvas::labelMoved);
        QTest::mousePress(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({200, 200}));
        QTest::mouseMove(m_canvas->viewport(), viewPoint({230, 210}));
        QTest::mouseMove(m_canvas->viewport(), viewPoint({260, 220}));
        QTest::mouseRelease(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({260, 220}));
        QCOMPARE(moved.size(), 1);
        QCOMPARE(moved[0][0].toLongLong(), 1);
        const Corners corners = moved[0][1].value<Corners>();
        QVERIFY(QLineF(corners[0], QPointF(160, 120)).length() < 3);
        QVERIFY(QLineF(corners[2], QPointF(360, 320)).length() < 3);
    }

    void cornerHandleMovesOneCorner()
    {
        m_canvas->selectLabel(2);
        QSignalSpy moved(m_canvas.get(), &FrameCanvas::labelMoved);
        const QPointF corner(850, 450); // bottom-right of label 2
        QTest::mousePress(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint(corner));
        QTest::mouseMove(m_canvas->viewport(), viewPoint(corner + QPointF(40, 20)));
        QTest::mouseRelease(m_canvas->viewport(), Qt::LeftButton, {},
                            viewPoint(corner + QPointF(40, 20)));
        QCOMPARE(moved.size(), 1);
        const Corners corners = moved[0][1].value<Corners>();
        QVERIFY(QLineF(corners[2], corner + QPointF(40, 20)).length() < 3);
        QCOMPARE(corners[0], QPointF(700, 300)); // the others stay
        QCOMPARE(corners[1], QPointF(850, 300));
    }

    void drawModeEmitsTheBox()
    {
        QSignalSpy drawn(m_canvas.get(), &FrameCanvas::boxDrawn);
        m_canvas->setDrawMode(true);
        QTest::mousePress(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({500, 500}));
        QTest::mouseMove(m_canvas->viewport(), viewPoint({560, 580}));
        QTest::mouseRelease(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({600, 620}));
        QCOMPARE(drawn.size(), 1);
        const QRectF box = drawn[0][0].toRectF();
        QVERIFY(QLineF(box.topLeft(), QPointF(500, 500)).length() < 3);
        QVERIFY(QLineF(box.bottomRight(), QPointF(600, 620)).length() < 3);
        QVERIFY(!m_canvas->drawMode()); // one box per W
    }

    void setLabelsKeepsSelection()
    {
        m_canvas->selectLabel(2);
        m_canvas->setLabels({square(1, 101, {100, 100}, 200), square(2, 103, {700, 300}, 150)});
        QCOMPARE(m_canvas->selectedLabelId(), 2);
        m_canvas->setLabels({square(1, 101, {100, 100}, 200)});
        QCOMPARE(m_canvas->selectedLabelId(), 0);
    }

    // Where a flag's evidence lies is outlined and named, the name inside the image even where
    // the square runs past the border; the outline is no label (a click selects nothing) and
    // hides with the labels.
    void reviewHintsShowWhereToLook()
    {
        const ReviewHint cut{
            "marker_cut",
            {QPointF(1150, 600), QPointF(1330, 600), QPointF(1330, 770), QPointF(1150, 770)}};
        m_canvas->setReviewHints({cut});
        QCOMPARE(m_canvas->reviewHintCount(), 1);
        const QString name = FlagWords::name("marker_cut");
        QGraphicsSimpleTextItem *tag = nullptr;
        for (QGraphicsItem *item : m_canvas->scene()->items())
            if (auto *text = dynamic_cast<QGraphicsSimpleTextItem *>(item);
                text && text->text().contains(name))
                tag = text;
        QVERIFY(tag);
        QVERIFY2(m_canvas->sceneRect().contains(tag->sceneBoundingRect()),
                 qPrintable(QStringLiteral("%1,%2")
                                .arg(tag->sceneBoundingRect().x())
                                .arg(tag->sceneBoundingRect().y())));
        const QPoint inside = viewPoint({1200, 680});
        QHelpEvent help(QEvent::ToolTip, inside, m_canvas->viewport()->mapToGlobal(inside));
        QApplication::sendEvent(m_canvas->viewport(), &help);
        QTRY_VERIFY(QToolTip::isVisible());
        QVERIFY2(QToolTip::text().contains(name), qPrintable(QToolTip::text()));
        QToolTip::hideText();
        QSignalSpy moved(m_canvas.get(), &FrameCanvas::labelMoved);
        QTest::mouseClick(m_canvas->viewport(), Qt::LeftButton, {}, viewPoint({1150, 680}));
        QCOMPARE(m_canvas->selectedLabelId(), 0);
        QCOMPARE(moved.count(), 0);
        m_canvas->setLabelsVisible(false);
        QVERIFY(!tag->isVisible());
        m_canvas->setLabelsVisible(true);
        QVERIFY(tag->isVisible());
        m_canvas->setReviewHints({});
        QCOMPARE(m_canvas->reviewHintCount(), 0);
    }

    void coloursFollowStatus_data()
    {
        QTest::addColumn<int>("status");
        QTest::addColumn<int>("source");
        QTest::newRow("auto") << int(LabelStatus::Auto) << int(LabelSource::Aruco);
        QTest::newRow("suggested") << int(LabelStatus::Suggested) << int(LabelSource::Propagated);
        QTest::newRow("accepted") << int(LabelStatus::Accepted) << int(LabelSource::Aruco);
        QTest::newRow("manual") << int(LabelStatus::Accepted) << int(LabelSource::Manual);
        QTest::newRow("rejected") << int(LabelStatus::Rejected) << int(LabelSource::Aruco);
    }
    void coloursFollowStatus()
    {
        QFETCH(int, status);
        QFETCH(int, source);
        Label l;
        l.status = LabelStatus(status);
        l.source = LabelSource(source);
        static QSet<QRgb> seen;
        const QRgb colour = FrameCanvas::colourFor(l).rgb();
        QVERIFY(!seen.contains(colour)); // five states, five colours
        seen.insert(colour);
    }
};

QTEST_MAIN(TestFrameCanvas)
#include "tst_framecanvas.moc"
