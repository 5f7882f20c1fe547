#include "canvas/framecanvas.h"

#include <QGraphicsPixmapItem>
#include <QGraphicsSimpleTextItem>
#include <QPen>
#include <QResizeEvent>

namespace markerlabel {

FrameCanvas::FrameCanvas(QWidget *parent)
    : QGraphicsView(parent)
{
    setScene(&m_scene);
    setRenderHints(QPainter::Antialiasing | QPainter::SmoothPixmapTransform);
    setBackgroundBrush(QColor(40, 40, 40));
    setDragMode(QGraphicsView::ScrollHandDrag);
}

QColor FrameCanvas::colourFor(const Label &label)
{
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
        return QColor(231, 76, 60); // red
    }
    return Qt::white;
}

void FrameCanvas::clear()
{
    m_overlay.clear();
    m_scene.clear();
}

void FrameCanvas::setLabelsVisible(bool visible)
{
    m_labelsVisible = visible;
    for (QGraphicsItem *item : m_overlay)
        item->setVisible(visible);
}

void FrameCanvas::showFrame(const QImage &image, const QList<Label> &labels, const MarkerSet &markers)
{
    clear();
    m_scene.addPixmap(QPixmap::fromImage(image));
    m_scene.setSceneRect(QRectF(QPointF(0, 0), image.size()));
    const double penWidth = std::max(2.0, image.width() / 500.0);
    for (const Label &label : labels) {
        const QColor colour = colourFor(label);
        QPolygonF polygon;
        for (const QPointF &p : label.corners)
            polygon << p;
        QPen boxPen(colour, penWidth, Qt::DashLine);
        boxPen.setCosmetic(false);
        m_overlay << m_scene.addRect(label.box, boxPen);
        m_overlay << m_scene.addPolygon(polygon, QPen(colour, penWidth));
        // The first corner (the marker's top-left as printed) gets a dot, so orientation shows.
        m_overlay << m_scene.addEllipse(QRectF(label.corners[0] - QPointF(penWidth * 2, penWidth * 2), QSizeF(penWidth * 4, penWidth * 4)),
                           QPen(colour), QBrush(colour));
        const std::optional<MarkerClass> cls = markers.classFor(label.markerId);
        auto *text = m_scene.addSimpleText(
            cls ? QStringLiteral("%1 %2").arg(label.markerId).arg(cls->name) : QString::number(label.markerId));
        QFont font = text->font();
        font.setPixelSize(int(std::max(14.0, image.height() / 36.0)));
        font.setBold(true);
        text->setFont(font);
        text->setBrush(colour);
        const QRectF textRect = text->boundingRect();
        auto *backing = m_scene.addRect(QRectF(QPointF(0, 0), textRect.size()), Qt::NoPen, QColor(0, 0, 0, 160));
        const QPointF at(label.box.left(), std::max(0.0, label.box.top() - textRect.height() - 2));
        backing->setPos(at);
        text->setPos(at);
        text->setZValue(2);
        backing->setZValue(1);
        m_overlay << text << backing;
    }
    setLabelsVisible(m_labelsVisible);
    fit();
}

void FrameCanvas::fit()
{
    if (!m_scene.sceneRect().isEmpty())
        fitInView(m_scene.sceneRect(), Qt::KeepAspectRatio);
}

void FrameCanvas::resizeEvent(QResizeEvent *event)
{
    QGraphicsView::resizeEvent(event);
    fit();
}

} // namespace markerlabel
