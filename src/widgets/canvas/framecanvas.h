#pragma once

#include "canvas/labelstyle.h"
#include "domain/markerset.h"
#include "domain/types.h"

#include <QGraphicsItemGroup>
#include <QGraphicsView>

namespace markerlabel {

class LabelItem;

// Shows one frame with its labels (corner polygon, box, "ID name", coloured by status) and turns
// mouse input into edit requests: select, drag to move, corner handles, draw a new box. It never
// changes labels itself: it emits what the person did, and the window applies it to the model,
// which sends the new state back through showFrame()/setLabels().
class FrameCanvas : public QGraphicsView
{
    Q_OBJECT
public:
    explicit FrameCanvas(QWidget *parent = nullptr);

    void showFrame(const QImage &image, const QList<Label> &labels, const MarkerSet &markers);
    void setLabels(const QList<Label> &labels); // same image, new label state; keeps the selection
    // Markers read outside the marker set: drawn grey, so they do not look like missed ones.
    void setIgnoredMarkers(const QList<IgnoredMarker> &markers);
    int ignoredMarkerCount() const { return int(m_ignored.size()); }
    // Where the frame's flags found their evidence: outlined with the flag's name, no label.
    void setReviewHints(const QList<ReviewHint> &hints);
    int reviewHintCount() const { return int(m_hints.size()); }
    void clear();

    void setLabelsVisible(bool visible);
    bool labelsVisible() const { return m_labelsVisible; }

    qint64 selectedLabelId() const { return m_selected; }
    void selectLabel(qint64 labelId); // 0 clears
    void selectNextLabel(int step = 1);

    void setDrawMode(bool on);
    bool drawMode() const { return m_drawMode; }
    // Four clicks place a marker's corners, the printed top-left first, clockwise; Esc cancels.
    void setCornerMode(bool on);
    bool cornerMode() const { return m_cornerMode; }

    void fitToWindow();
    void zoomActualSize();
    double zoom() const;

    static QColor colourFor(const Label &label);
    const MarkerSet &markers() const { return m_markers; }

    // Called by label items.
    void itemEdited(qint64 labelId, const Corners &corners) { emit labelMoved(labelId, corners); }
    void itemPressed(qint64 labelId) { selectLabel(labelId); }

signals:
    void selectionChanged(qint64 labelId);
    void labelMoved(qint64 labelId, const markerlabel::Corners &corners);
    void boxDrawn(const QRectF &box); // image coordinates
    void quadDrawn(const markerlabel::Corners &corners);
    void drawingCancelled();
    void labelActivated(qint64 labelId); // double click: pick another ID
    void zoomChanged(double zoom);       // 1 is one image pixel per screen pixel

protected:
    void resizeEvent(QResizeEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void mouseDoubleClickEvent(QMouseEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;

private:
    void rebuildLabels(const QList<Label> &labels);
    QGraphicsItemGroup *addOutline(const Corners &corners, LabelStyle::Kind kind,
                                   const QString &tagText, const QString &toolTip);
    void removeOutlines(QList<QGraphicsItemGroup *> &groups);
    QGraphicsScene m_scene;
    QGraphicsPixmapItem *m_pixmap = nullptr;
    QList<LabelItem *> m_items;
    QList<QGraphicsItemGroup *> m_ignored;
    QList<QGraphicsItemGroup *> m_hints;
    MarkerSet m_markers;
    qint64 m_selected = 0;
    bool m_labelsVisible = true;
    bool m_fitMode = true;
    bool m_drawMode = false;
    QPointF m_drawStart;
    QGraphicsRectItem *m_rubberBand = nullptr;
    bool m_cornerMode = false;
    QList<QPointF> m_cornerClicks;
    QGraphicsPathItem *m_cornerPath = nullptr;
    void showCornerClicks();
};

} // namespace markerlabel
