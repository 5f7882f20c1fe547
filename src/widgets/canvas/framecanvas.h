#pragma once

#include "detection/markerset.h"
#include "project/types.h"

#include <QGraphicsView>

namespace markerlabel {

// Shows one frame with its labels: corner polygon, box, and "ID name", coloured by status.
class FrameCanvas : public QGraphicsView
{
    Q_OBJECT
public:
    explicit FrameCanvas(QWidget *parent = nullptr);

    void showFrame(const QImage &image, const QList<Label> &labels, const MarkerSet &markers);
    void clear();
    // Hides or shows the label overlay (the image stays), e.g. to look at a marker unobstructed.
    void setLabelsVisible(bool visible);
    bool labelsVisible() const { return m_labelsVisible; }
    static QColor colourFor(const Label &label);

protected:
    void resizeEvent(QResizeEvent *event) override;

private:
    void fit();
    QGraphicsScene m_scene;
    QList<QGraphicsItem *> m_overlay;
    bool m_labelsVisible = true;
};

} // namespace markerlabel
