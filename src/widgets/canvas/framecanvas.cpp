#include "canvas/framecanvas.h"

#include "canvas/labelitem.h"

#include <QGraphicsPixmapItem>
#include <QGraphicsRectItem>
#include <QMouseEvent>
#include <QScrollBar>
#include <QWheelEvent>

namespace markerlabel {

FrameCanvas::FrameCanvas(QWidget *parent)
    : QGraphicsView(parent)
{
    qRegisterMetaType<Corners>("markerlabel::Corners");
    setScene(&m_scene);
    setRenderHints(QPainter::Antialiasing | QPainter::SmoothPixmapTransform);
    setBackgroundBrush(QColor(40, 40, 40));
    setDragMode(QGraphicsView::ScrollHandDrag);
    setTransformationAnchor(QGraphicsView::NoAnchor);
    setFocusPolicy(Qt::StrongFocus);
}

QColor FrameCanvas::colourFor(const Label &label)
{
    if (label.status == LabelStatus::Rejected)
        return QColor(231, 76, 60); // red
    if (label.source == LabelSource::Manual)
        return QColor(52, 152, 219); // blue
    switch (label.status) {
    case LabelStatus::Auto:
        return QColor(46, 204, 113); // green
    case LabelStatus::Suggested:
        return QColor(241, 196, 15); // yellow
    case LabelStatus::Accepted:
        return QColor(26, 188, 156); // teal
    case LabelStatus::Rejected:
        break;
    }
    return Qt::white;
}

void FrameCanvas::clear()
{
    m_items.clear();
    m_scene.clear();
    m_pixmap = nullptr;
    m_rubberBand = nullptr;
    if (m_selected != 0) {
        m_selected = 0;
        emit selectionChanged(0);
    }
}

void FrameCanvas::setLabelsVisible(bool visible)
{
    m_labelsVisible = visible;
    for (LabelItem *item : m_items)
        item->setVisible(visible);
}

void FrameCanvas::showFrame(const QImage &image, const QList<Label> &labels, const MarkerSet &markers)
{
    clear();
    m_markers = markers;
    m_pixmap = m_scene.addPixmap(QPixmap::fromImage(image));
    m_pixmap->setZValue(0);
    m_scene.setSceneRect(QRectF(QPointF(0, 0), image.size()));
    rebuildLabels(labels);
    if (m_fitMode)
        fitToWindow();
}

void FrameCanvas::setLabels(const QList<Label> &labels)
{
    const qint64 keep = m_selected;
    for (LabelItem *item : m_items) {
        m_scene.removeItem(item);
        delete item;
    }
    m_items.clear();
    m_selected = 0;
    rebuildLabels(labels);
    selectLabel(keep);
}

void FrameCanvas::rebuildLabels(const QList<Label> &labels)
{
    const double unit = std::max(1.5, m_scene.sceneRect().width() / 640.0);
    for (const Label &label : labels) {
        const std::optional<MarkerClass> cls = m_markers.classFor(label.markerId);
        const QString tag = cls && cls->name != QString::number(label.markerId)
                                ? QStringLiteral("%1 %2").arg(label.markerId).arg(cls->name)
                                : QString::number(label.markerId);
        auto *item = new LabelItem(this, label, tag, unit);
        item->setVisible(m_labelsVisible);
        m_scene.addItem(item);
        m_items.append(item);
    }
}

void FrameCanvas::selectLabel(qint64 labelId)
{
    bool found = false;
    for (LabelItem *item : m_items) {
        const bool selected = item->label().id == labelId;
        item->setSelectedLook(selected);
        found |= selected;
    }
    const qint64 now = found ? labelId : 0;
    if (now != m_selected) {
        m_selected = now;
        emit selectionChanged(now);
    }
}

void FrameCanvas::selectNextLabel(int step)
{
    if (m_items.isEmpty())
        return;
    qsizetype current = -1;
    for (qsizetype i = 0; i < m_items.size(); ++i)
        if (m_items[i]->label().id == m_selected)
            current = i;
    const qsizetype n = m_items.size();
    const qsizetype next = current < 0 ? (step > 0 ? 0 : n - 1) : ((current + step) % n + n) % n;
    selectLabel(m_items[next]->label().id);
}

void FrameCanvas::setDrawMode(bool on)
{
    m_drawMode = on;
    setDragMode(on ? QGraphicsView::NoDrag : QGraphicsView::ScrollHandDrag);
    viewport()->setCursor(on ? Qt::CrossCursor : Qt::OpenHandCursor);
}

void FrameCanvas::fitToWindow()
{
    m_fitMode = true;
    if (!m_scene.sceneRect().isEmpty())
        fitInView(m_scene.sceneRect(), Qt::KeepAspectRatio);
}

void FrameCanvas::zoomActualSize()
{
    m_fitMode = false;
    resetTransform();
}

double FrameCanvas::zoom() const { return transform().m11(); }

void FrameCanvas::resizeEvent(QResizeEvent *event)
{
    QGraphicsView::resizeEvent(event);
    if (m_fitMode)
        fitToWindow();
}

void FrameCanvas::wheelEvent(QWheelEvent *event)
{
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0)
        return;
    const double factor = std::pow(1.2, steps);
    const double next = std::clamp(zoom() * factor, 0.05, 40.0);
    m_fitMode = false;
    // Keep the image point under the cursor where it is (the wheel's position, not the pointer's,
    // which may differ for synthetic events).
    const QPointF cursor = event->position();
    const QPointF anchor = mapToScene(cursor.toPoint());
    const QPointF centre = mapToScene(viewport()->rect().center());
    const double f = next / zoom();
    scale(f, f);
    centerOn(anchor + (centre - anchor) / f);
    event->accept();
}

void FrameCanvas::mousePressEvent(QMouseEvent *event)
{
    if (m_drawMode && event->button() == Qt::LeftButton) {
        m_drawStart = mapToScene(event->pos());
        m_rubberBand = m_scene.addRect(QRectF(m_drawStart, m_drawStart), QPen(QColor(52, 152, 219), 2, Qt::DashLine));
        m_rubberBand->setZValue(10);
        event->accept();
        return;
    }
    QGraphicsView::mousePressEvent(event);
    if (!itemAt(event->pos()) || itemAt(event->pos()) == m_pixmap)
        selectLabel(0);
}

void FrameCanvas::mouseMoveEvent(QMouseEvent *event)
{
    if (m_rubberBand) {
        m_rubberBand->setRect(QRectF(m_drawStart, mapToScene(event->pos())).normalized());
        return;
    }
    QGraphicsView::mouseMoveEvent(event);
}

void FrameCanvas::mouseReleaseEvent(QMouseEvent *event)
{
    if (m_rubberBand) {
        const QRectF box = QRectF(m_drawStart, mapToScene(event->pos())).normalized().intersected(m_scene.sceneRect());
        m_scene.removeItem(m_rubberBand);
        delete m_rubberBand;
        m_rubberBand = nullptr;
        setDrawMode(false);
        if (box.width() >= 3 && box.height() >= 3)
            emit boxDrawn(box);
        return;
    }
    QGraphicsView::mouseReleaseEvent(event);
}

void FrameCanvas::mouseDoubleClickEvent(QMouseEvent *event)
{
    QGraphicsView::mouseDoubleClickEvent(event);
    if (m_selected != 0)
        emit labelActivated(m_selected);
}

} // namespace markerlabel
