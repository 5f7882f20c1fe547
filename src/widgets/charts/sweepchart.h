#pragma once

#include "evaluation/sweep.h"

#include <QWidget>

class QChart;
class QChartView;
class QLabel;
class QListWidget;

namespace markerlabel {

// The sweep in the GUI: recognition and misidentification rate against the threshold (Qt
// Charts), the model as a curve, OpenCV as dashed lines; hovering a point shows its values.
// Export buttons write PNG, SVG and CSV; the lists of frames where the model and OpenCV differ
// are clickable.
class SweepChart : public QWidget
{
    Q_OBJECT
public:
    explicit SweepChart(QWidget *parent = nullptr);

    void setResult(const SweepResult &result);
    const SweepResult &result() const { return m_result; }
    QString hoverText() const; // also what saving said
    QString legendText() const;
    bool saveImages(const QString &basePath,
                    QString *error) const; // BASE-recognition.png/.svg, ...
    bool saveCsv(const QString &path, QString *error) const;
    QList<QChartView *> views() const { return m_views; }

signals:
    void frameActivated(const QString &displayName);

private:
    void rebuild();
    QChart *makeChart(int metric, bool withLegend) const; // 0 recognition, 1 misidentification
    SweepResult m_result;
    QList<QChartView *> m_views;
    QLabel *m_hover;
    QLabel *m_recommendation;
    QLabel *m_legend;
    QListWidget *m_modelBetter;
    QListWidget *m_openCvBetter;
};

} // namespace markerlabel
