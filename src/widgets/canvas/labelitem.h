#pragma once

#include "domain/types.h"

#include <QGraphicsItem>

namespace markerlabel {

class FrameCanvas;

// One label on the canvas: polygon through the four corners, its axis-aligned box, a dot on the
// first corner and the "ID name" tag. Dragging the body moves it; dragging a corner handle
// (shown when selected) moves that corner. Edits are reported to the canvas on release.
class LabelItem : public QGraphicsItem
{
public:
    // "model m.onnx, confidence 0.83; verified: …" for a model's proposal.
    static QString modelOrigin(const Label &label);
    LabelItem(FrameCanvas *canvas, const Label &label, const QString &tag, double unit);

    const Label &label() const { return m_label; }
    void setSelectedLook(bool selected);
    QRectF boundingRect() const override;
    QPainterPath shape() const override;
    void paint(QPainter *painter, const QStyleOptionGraphicsItem *option, QWidget *widget) override;

protected:
    void mousePressEvent(QGraphicsSceneMouseEvent *event) override;
    void mouseMoveEvent(QGraphicsSceneMouseEvent *event) override;
    void mouseReleaseEvent(QGraphicsSceneMouseEvent *event) override;

private:
    int handleAt(const QPointF &pos) const;
    QRectF tagRect() const;
    QPolygonF polygon() const;

    FrameCanvas *m_canvas;
    Label m_label;
    QString m_tag;
    double m_unit; // pen width in image pixels, scaled to the image size
    bool m_selectedLook = false;
    int m_dragHandle = -1; // -1: none, 4: the whole label
    QPointF m_dragStart;
    Corners m_startCorners{};
};

} // namespace markerlabel
