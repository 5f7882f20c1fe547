#include "canvas/labelitem.h"

#include "canvas/framecanvas.h"
#include "canvas/labelstyle.h"

#include <QFontMetricsF>
#include <QGraphicsSceneMouseEvent>
#include <QPainter>

namespace markerlabel {

namespace {
QFont tagFont(double unit)
{
    QFont font;
    font.setPixelSize(int(std::max(13.0, unit * 9)));
    font.setBold(true);
    return font;
}
} // namespace

QString LabelItem::modelOrigin(const Label &label)
{
    QString check;
    switch (label.check) {
    case ModelCheck::Verified:
        check = FrameCanvas::tr("verified: the detector reads this ID here");
        break;
    case ModelCheck::Corrected:
        check = FrameCanvas::tr("the model saw another ID; the detector reads this one");
        break;
    case ModelCheck::Unverified:
        check = FrameCanvas::tr("unverified: the detector reads nothing here, the model's box");
        break;
    case ModelCheck::None:
        break;
    }
    return FrameCanvas::tr("model %1, confidence %2; %3")
        .arg(label.model)
        .arg(label.confidence, 0, 'f', 2)
        .arg(check);
}

LabelItem::LabelItem(FrameCanvas *canvas, const Label &label, const QString &tag, double unit)
    : m_canvas(canvas)
    , m_label(label)
    , m_tag(tag)
    , m_unit(unit)
{
    setAcceptedMouseButtons(Qt::LeftButton);
    setCursor(Qt::SizeAllCursor);
    setZValue(label.status == LabelStatus::Rejected ? 1 : 2);
    // Hovering tells where a label came from: a person, a neighbour, or which detector passes.
    QString origin = keyword(label.source);
    if (label.source == LabelSource::Aruco && !label.pass.isEmpty())
        origin = FrameCanvas::tr("ArUco, read by %1")
                     .arg(QString(label.pass).replace(u'+', QStringLiteral(", ")));
    if (label.source == LabelSource::Model)
        origin = modelOrigin(label);
    QString state = keyword(label.status);
    if (label.source == LabelSource::Manual && label.pass.startsWith(QLatin1String("corrected")))
        state += QStringLiteral(", ") + label.pass; // "corrected from 213 (aruco default)"
    setToolTip(FrameCanvas::tr("%1 — %2, %3").arg(tag, state, origin));
}

void LabelItem::setSelectedLook(bool selected)
{
    m_selectedLook = selected;
    setZValue(selected ? 3 : (m_label.status == LabelStatus::Rejected ? 1 : 2));
    update();
}

QPolygonF LabelItem::polygon() const
{
    QPolygonF p;
    for (const QPointF &c : m_label.corners)
        p << c;
    return p;
}

QRectF LabelItem::tagRect() const
{
    const QFontMetricsF metrics(tagFont(m_unit));
    const QRectF box = boundingBox(m_label.corners);
    const QSizeF size(metrics.horizontalAdvance(m_tag) + 2 * m_unit, metrics.height());
    return QRectF(QPointF(box.left(), box.top() - size.height() - m_unit), size);
}

QRectF LabelItem::boundingRect() const
{
    const double pad = 4 * m_unit;
    return boundingBox(m_label.corners).adjusted(-pad, -pad, pad, pad).united(tagRect());
}

QPainterPath LabelItem::shape() const
{
    QPainterPath path;
    path.addPolygon(polygon());
    path.closeSubpath();
    path.addRect(tagRect());
    if (m_selectedLook)
        for (const QPointF &c : m_label.corners)
            path.addEllipse(c, 4 * m_unit, 4 * m_unit);
    return path;
}

void LabelItem::paint(QPainter *painter, const QStyleOptionGraphicsItem *, QWidget *)
{
    const LabelStyle::Kind kind = LabelStyle::kindOf(m_label);
    const QColor colour = LabelStyle::look(kind).colour;
    const QColor halo = LabelStyle::haloFor(colour);
    const double width = m_selectedLook ? m_unit * 2 : m_unit;
    painter->setRenderHint(QPainter::Antialiasing);
    painter->setBrush(Qt::NoBrush);
    // A faint box: what a detect export writes for this label.
    QColor faint = colour;
    faint.setAlpha(140);
    painter->setPen(QPen(faint, m_unit * 0.4, Qt::DashLine));
    painter->drawRect(boundingBox(m_label.corners));
    // The outline on a halo, so every colour shows on light plates and dark floors alike; the
    // line style says the status without colour.
    painter->setPen(QPen(halo, width + 1.4 * m_unit, Qt::SolidLine, Qt::FlatCap, Qt::MiterJoin));
    painter->drawPolygon(polygon());
    painter->setPen(LabelStyle::pen(kind, width));
    painter->drawPolygon(polygon());
    // The first corner (the marker's top-left as printed) gets a dot, so orientation shows.
    painter->setPen(QPen(halo, 0.6 * m_unit));
    painter->setBrush(colour);
    painter->drawEllipse(m_label.corners[0], 2 * m_unit, 2 * m_unit);
    const QRectF tag = tagRect();
    painter->setPen(m_selectedLook ? QPen(Qt::white, 0.6 * m_unit) : Qt::NoPen);
    painter->setBrush(colour);
    painter->drawRect(tag);
    painter->setPen(colour.lightness() > 110 ? Qt::black : Qt::white);
    painter->setFont(tagFont(m_unit));
    painter->drawText(tag, Qt::AlignCenter, m_tag);
    if (m_selectedLook) {
        painter->setPen(QPen(Qt::white, m_unit * 0.5));
        painter->setBrush(colour);
        for (const QPointF &c : m_label.corners)
            painter->drawRect(
                QRectF(c - QPointF(3 * m_unit, 3 * m_unit), QSizeF(6 * m_unit, 6 * m_unit)));
    }
}

int LabelItem::handleAt(const QPointF &pos) const
{
    if (!m_selectedLook)
        return -1;
    for (int i = 0; i < 4; ++i)
        if (QLineF(pos, m_label.corners[i]).length() <= 5 * m_unit)
            return i;
    return -1;
}

void LabelItem::mousePressEvent(QGraphicsSceneMouseEvent *event)
{
    m_canvas->itemPressed(m_label.id);
    const int handle = handleAt(event->pos());
    m_dragHandle = handle >= 0 ? handle : 4;
    m_dragStart = event->pos();
    m_startCorners = m_label.corners;
    event->accept();
}

void LabelItem::mouseMoveEvent(QGraphicsSceneMouseEvent *event)
{
    if (m_dragHandle < 0)
        return;
    prepareGeometryChange();
    const QPointF delta = event->pos() - m_dragStart;
    if (m_dragHandle == 4) {
        for (int i = 0; i < 4; ++i)
            m_label.corners[i] = m_startCorners[i] + delta;
    } else {
        m_label.corners[m_dragHandle] = m_startCorners[m_dragHandle] + delta;
    }
    update();
}

void LabelItem::mouseReleaseEvent(QGraphicsSceneMouseEvent *event)
{
    const bool moved = QLineF(event->pos(), m_dragStart).length() > 0.5;
    m_dragHandle = -1;
    if (moved)
        m_canvas->itemEdited(m_label.id, m_label.corners);
}

} // namespace markerlabel
