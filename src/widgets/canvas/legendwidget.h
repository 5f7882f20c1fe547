#pragma once

#include "canvas/labelstyle.h"

#include <QWidget>

namespace markerlabel {

// What the colours and lines mean, in the window: every label look drawn with the canvas's own
// pens, and the frame list's status squares. Each entry's tooltip says what it means.
class LegendWidget : public QWidget
{
    Q_OBJECT
public:
    explicit LegendWidget(QWidget *parent = nullptr);

    struct Entry {
        QString name;
        QString meaning;
        QColor colour;
        bool square = false; // a frame-list square; otherwise a label line
        Qt::PenStyle line = Qt::SolidLine;
    };
    const QList<Entry> &entries() const { return m_entries; }
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override { return sizeHint(); }

protected:
    void paintEvent(QPaintEvent *event) override;
    bool event(QEvent *event) override;

private:
    QRect rowRect(int index) const;
    int rowHeight() const;
    QList<Entry> m_entries;
};

} // namespace markerlabel
