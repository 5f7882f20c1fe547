#include "canvas/framecanvas.h"
#include "canvas/labelstyle.h"

#include "canvas/labelitem.h"
#include "review/flagwords.h"

#include <QGraphicsPathItem>
#include <QGraphicsPixmapItem>
#include <QGraphicsRectItem>
#include <QGraphicsSimpleTextItem>
#include <QKeyEvent>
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
    return LabelStyle::lookFor(label).colour;
}

void FrameCanvas::clear()
{
    m_items.clear();
    m_ignored.clear();
    m_hints.clear();
    m_scene.clear();
    m_pixmap = nullptr;
    m_rubberBand = nullptr;
    m_cornerPath = nullptr;
    m_cornerClicks.clear();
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
    for (QGraphicsItemGroup *group : m_ignored + m_hints)
        group->setVisible(visible);
}

// An outline that is no label: a halo, the kind's line and a tag below it; not editable.
QGraphicsItemGroup *FrameCanvas::addOutline(const Corners &corners, LabelStyle::Kind kind,
                                            const QString &tagText, const QString &toolTip)
{
    const double unit = std::max(1.5, m_scene.sceneRect().width() / 640.0);
    const LabelStyle::Look look = LabelStyle::look(kind);
    QPolygonF outline;
    for (const QPointF &c : corners)
        outline << c;
    auto *group = new QGraphicsItemGroup;
    auto *halo = new QGraphicsPolygonItem(outline);
    halo->setPen(QPen(LabelStyle::haloFor(look.colour), 2.2 * unit));
    auto *line = new QGraphicsPolygonItem(outline);
    line->setPen(LabelStyle::pen(kind, 0.8 * unit));
    auto *tag = new QGraphicsSimpleTextItem(tagText);
    QFont font;
    font.setPixelSize(int(std::max(12.0, unit * 7)));
    tag->setFont(font);
    tag->setBrush(look.colour);
    // Below the outline, or above it where it reaches the image's bottom (a cut square).
    const QRectF box = boundingBox(corners);
    QPointF at = box.bottomLeft() + QPointF(0, unit);
    if (at.y() + tag->boundingRect().height() > m_scene.sceneRect().bottom())
        at = box.topLeft() - QPointF(0, unit + tag->boundingRect().height());
    at.setX(std::clamp(at.x(), m_scene.sceneRect().left(),
                       std::max(m_scene.sceneRect().left(),
                                m_scene.sceneRect().right() - tag->boundingRect().width())));
    at.setY(std::max(at.y(), m_scene.sceneRect().top()));
    tag->setPos(at);
    auto *tagBack = new QGraphicsRectItem(
        tag->mapRectToParent(tag->boundingRect()).adjusted(-unit, 0, unit, 0));
    tagBack->setPen(Qt::NoPen);
    tagBack->setBrush(QColor(0, 0, 0, 150));
    for (QGraphicsItem *item : std::initializer_list<QGraphicsItem *>{halo, line, tagBack, tag})
        group->addToGroup(item);
    group->setToolTip(toolTip);
    group->setZValue(1);
    group->setVisible(m_labelsVisible);
    m_scene.addItem(group);
    return group;
}

void FrameCanvas::removeOutlines(QList<QGraphicsItemGroup *> &groups)
{
    for (QGraphicsItemGroup *group : groups) {
        m_scene.removeItem(group);
        delete group;
    }
    groups.clear();
}

void FrameCanvas::setIgnoredMarkers(const QList<IgnoredMarker> &markers)
{
    removeOutlines(m_ignored);
    const QString meaning = LabelStyle::look(LabelStyle::Kind::Ignored).meaning;
    for (const IgnoredMarker &marker : markers)
        m_ignored.append(addOutline(marker.corners, LabelStyle::Kind::Ignored,
                                    tr("%1 · not in the set").arg(marker.markerId),
                                    tr("%1 — %2").arg(marker.markerId).arg(meaning)));
}

void FrameCanvas::setReviewHints(const QList<ReviewHint> &hints)
{
    removeOutlines(m_hints);
    const QString meaning = LabelStyle::look(LabelStyle::Kind::Hint).meaning;
    for (const ReviewHint &hint : hints) {
        const QString why = FlagWords::name(hint.reason);
        m_hints.append(addOutline(hint.corners, LabelStyle::Kind::Hint, tr("%1?").arg(why),
                                  tr("%1 — %2").arg(why, meaning)));
    }
}

void FrameCanvas::showFrame(const QImage &image, const QList<Label> &labels,
                            const MarkerSet &markers)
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
        QString tag = cls && cls->name != QString::number(label.markerId)
                          ? QStringLiteral("%1 %2").arg(label.markerId).arg(cls->name)
                          : QString::number(label.markerId);
        if (label.source == LabelSource::Model && label.status == LabelStatus::Suggested)
            tag += QStringLiteral(" · %1 %2")
                       .arg(label.confidence, 0, 'f', 2)
                       .arg(label.check == ModelCheck::Unverified ? QStringLiteral("?")
                                                                  : QStringLiteral("✓"));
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
    emit zoomChanged(zoom());
}

void FrameCanvas::zoomActualSize()
{
    m_fitMode = false;
    resetTransform();
    emit zoomChanged(zoom());
}

double FrameCanvas::zoom() const
{
    return transform().m11();
}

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
    emit zoomChanged(zoom());
}

void FrameCanvas::setCornerMode(bool on)
{
    m_cornerMode = on;
    m_cornerClicks.clear();
    if (on)
        setDrawMode(false);
    viewport()->setCursor(on ? Qt::CrossCursor : Qt::OpenHandCursor);
    setDragMode(on ? QGraphicsView::NoDrag : QGraphicsView::ScrollHandDrag);
    showCornerClicks();
}

void FrameCanvas::showCornerClicks()
{
    if (m_cornerClicks.isEmpty()) {
        if (m_cornerPath) {
            m_scene.removeItem(m_cornerPath);
            delete m_cornerPath;
            m_cornerPath = nullptr;
        }
        return;
    }
    if (!m_cornerPath) {
        m_cornerPath =
            m_scene.addPath(QPainterPath(), QPen(QColor(0x00, 0x72, 0xb2), 2, Qt::DashLine));
        m_cornerPath->setZValue(10);
    }
    const double unit = std::max(1.5, m_scene.sceneRect().width() / 640.0);
    QPainterPath path;
    path.moveTo(m_cornerClicks.first());
    for (const QPointF &p : m_cornerClicks) {
        path.lineTo(p);
        path.addEllipse(p, 2 * unit, 2 * unit);
        path.moveTo(p);
    }
    m_cornerPath->setPath(path);
}

void FrameCanvas::keyPressEvent(QKeyEvent *event)
{
    if (event->key() == Qt::Key_Escape && (m_cornerMode || m_drawMode)) {
        setCornerMode(false);
        setDrawMode(false);
        emit drawingCancelled();
        event->accept();
        return;
    }
    QGraphicsView::keyPressEvent(event);
}

void FrameCanvas::mousePressEvent(QMouseEvent *event)
{
    if (m_cornerMode && event->button() == Qt::LeftButton) {
        const QRectF bounds = m_scene.sceneRect();
        const QPointF p = mapToScene(event->pos());
        m_cornerClicks << QPointF(std::clamp(p.x(), bounds.left(), bounds.right()),
                                  std::clamp(p.y(), bounds.top(), bounds.bottom()));
        event->accept();
        if (m_cornerClicks.size() < 4) {
            showCornerClicks();
            return;
        }
        const Corners corners{m_cornerClicks[0], m_cornerClicks[1], m_cornerClicks[2],
                              m_cornerClicks[3]};
        setCornerMode(false);
        emit quadDrawn(corners);
        return;
    }
    if (m_drawMode && event->button() == Qt::LeftButton) {
        m_drawStart = mapToScene(event->pos());
        m_rubberBand = m_scene.addRect(QRectF(m_drawStart, m_drawStart),
                                       QPen(QColor(52, 152, 219), 2, Qt::DashLine));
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
        const QRectF box = QRectF(m_drawStart, mapToScene(event->pos()))
                               .normalized()
                               .intersected(m_scene.sceneRect());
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
