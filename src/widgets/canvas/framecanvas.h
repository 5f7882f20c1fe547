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
    static QColor colourFor(const Label &label);

protected:
    void resizeEvent(QResizeEvent *event) override;

private:
    void fit();
    QGraphicsScene m_scene;
};

} // namespace markerlabel
