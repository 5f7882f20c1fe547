#pragma once

#include "evaluation/sweep.h"

#include <QSize>

class QPainter;

namespace markerlabel {

// The paper's Figures 4 and 5 for a sweep: a rate (in percent) against the confidence threshold,
// the model as a curve with points, each OpenCV baseline as a dashed line, legend and title.
// Needs a QGuiApplication (fonts); the offscreen platform is enough.
class SweepPlot
{
public:
    enum class Metric { Recognition, Misidentification };
    static void render(QPainter &painter, const QRectF &area, const SweepResult &result,
                       Metric metric);
    static bool savePng(const SweepResult &result, Metric metric, const QString &path,
                        QSize size = {900, 600});
    static bool saveSvg(const SweepResult &result, Metric metric, const QString &path,
                        QSize size = {900, 600});
    // recognition.png/.svg and misidentification.png/.svg in `dir`.
    static bool writeAll(const SweepResult &result, const QString &dir, QString *error);
};

} // namespace markerlabel
