#pragma once

#include "domain/markerset.h"
#include "domain/types.h"

#include <QWidget>

class QTableWidget;

namespace markerlabel {

// The current frame's labels as a table — ID and name, status, source, pass — beside the canvas,
// as LabelImg, CVAT and X-AnyLabeling have. A thin view: selecting a row selects the label on the
// canvas (so the window's keys act on it) and the canvas's selection selects the row.
class LabelPanel : public QWidget
{
    Q_OBJECT
public:
    explicit LabelPanel(QWidget *parent = nullptr);

    void setLabels(const QList<Label> &labels, const MarkerSet &markers, int ignoredMarkers);
    void selectLabel(qint64 labelId); // from the canvas; 0 clears
    qint64 selectedLabelId() const;
    QTableWidget *table() const { return m_table; }
    int rowOf(qint64 labelId) const;

signals:
    void labelSelected(qint64 labelId);
    void labelActivated(qint64 labelId); // double click or Enter: pick another ID

private:
    QTableWidget *m_table;
    QList<qint64> m_ids;
    bool m_updating = false;
};

} // namespace markerlabel
