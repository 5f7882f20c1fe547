#include "evaluation/sweepplot.h"

#include <QDir>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>

namespace markerlabel {

namespace {
double valueOf(const MatchCounts &c, SweepPlot::Metric m)
{
    return 100.0 *
           (m == SweepPlot::Metric::Recognition ? c.recognitionRate() : c.misidentificationRate());
}

QColor colourOf(const QString &method)
{
    if (method == QLatin1String("model"))
        return QColor(31, 119, 180);
    if (method == QLatin1String("opencv_default"))
        return QColor(214, 39, 40);
    return QColor(44, 160, 44);
}

QString labelOf(const QString &method)
{
    if (method == QLatin1String("model"))
        return QStringLiteral("YOLO model");
    if (method == QLatin1String("opencv_default"))
        return QStringLiteral("OpenCV, default parameters");
    return QStringLiteral("OpenCV, MarkerLabel robust passes");
}
} // namespace

void SweepPlot::render(QPainter &p, const QRectF &area, const SweepResult &result, Metric metric)
{
    p.save();
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(area, Qt::white);
    QFont font = p.font();
    font.setPixelSize(int(std::max(12.0, area.height() / 40)));
    QFont titleFont = font;
    titleFont.setPixelSize(int(font.pixelSize() * 1.4));
    titleFont.setBold(true);
    const QFontMetricsF fm(font);
    const QString title = metric == Metric::Recognition
                              ? QStringLiteral("Recognition rate vs confidence threshold")
                              : QStringLiteral("Misidentification rate vs confidence threshold");
    const QString yLabel = metric == Metric::Recognition
                               ? QStringLiteral("recognition rate (%)")
                               : QStringLiteral("misidentification rate (%)");
    const QRectF plot =
        area.adjusted(fm.height() * 4.5, fm.height() * 3.2, -fm.height() * 1.5, -fm.height() * 3.5);

    QList<double> thresholds;
    for (const SweepRow &r : result.rows)
        if (r.threshold)
            thresholds << *r.threshold;
    const double xMin = thresholds.isEmpty() ? 0.3 : thresholds.first();
    const double xMax =
        thresholds.isEmpty() || thresholds.last() <= xMin ? xMin + 0.5 : thresholds.last();
    const double pad = (xMax - xMin) * 0.04;
    auto X = [&](double t) {
        return plot.left() + (t - (xMin - pad)) / (xMax - xMin + 2 * pad) * plot.width();
    };
    auto Y = [&](double v) { return plot.bottom() - v / 100.0 * plot.height(); };

    p.setFont(titleFont);
    p.setPen(Qt::black);
    p.drawText(QRectF(area.left(), area.top() + fm.height() * 0.5, area.width(), fm.height() * 2),
               Qt::AlignCenter, title);
    p.setFont(font);
    // Grid and axes.
    for (int v = 0; v <= 100; v += 10) {
        p.setPen(QPen(QColor(225, 225, 225), 1));
        p.drawLine(QPointF(plot.left(), Y(v)), QPointF(plot.right(), Y(v)));
        p.setPen(Qt::black);
        p.drawText(QRectF(plot.left() - fm.height() * 3, Y(v) - fm.height() / 2, fm.height() * 2.6,
                          fm.height()),
                   Qt::AlignRight | Qt::AlignVCenter, QString::number(v));
    }
    for (double t : thresholds) {
        p.setPen(QPen(QColor(235, 235, 235), 1));
        p.drawLine(QPointF(X(t), plot.top()), QPointF(X(t), plot.bottom()));
        p.setPen(Qt::black);
        p.drawText(QRectF(X(t) - fm.height() * 2, plot.bottom() + 4, fm.height() * 4, fm.height()),
                   Qt::AlignCenter, QString::number(t, 'f', 2));
    }
    p.setPen(QPen(Qt::black, 1.5));
    p.drawRect(plot);
    p.drawText(
        QRectF(plot.left(), plot.bottom() + fm.height() * 1.6, plot.width(), fm.height() * 1.4),
        Qt::AlignCenter, QStringLiteral("confidence threshold"));
    p.save();
    p.translate(area.left() + fm.height() * 1.1, plot.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-plot.height() / 2, -fm.height(), plot.height(), fm.height() * 1.6),
               Qt::AlignCenter, yLabel);
    p.restore();

    // Baselines as dashed lines across, the model as a curve with points.
    QStringList legend;
    for (const SweepRow &r : result.rows) {
        if (r.threshold)
            continue;
        p.setPen(QPen(colourOf(r.method), 2.5, Qt::DashLine));
        p.drawLine(QPointF(plot.left(), Y(valueOf(r.counts, metric))),
                   QPointF(plot.right(), Y(valueOf(r.counts, metric))));
        legend << r.method;
    }
    QPainterPath curve;
    bool first = true;
    for (const SweepRow &r : result.rows) {
        if (!r.threshold)
            continue;
        const QPointF pt(X(*r.threshold), Y(valueOf(r.counts, metric)));
        first ? curve.moveTo(pt) : curve.lineTo(pt);
        first = false;
    }
    if (!first) {
        p.setPen(QPen(colourOf(QStringLiteral("model")), 3));
        p.setBrush(Qt::NoBrush);
        p.drawPath(curve);
        p.setBrush(colourOf(QStringLiteral("model")));
        for (const SweepRow &r : result.rows)
            if (r.threshold)
                p.drawEllipse(QPointF(X(*r.threshold), Y(valueOf(r.counts, metric))), 5, 5);
        legend.prepend(QStringLiteral("model"));
    }
    // Legend box in the corner where the curves are least likely to be (top right for
    // misidentification, bottom right for recognition).
    const double lineH = fm.height() * 1.3;
    double widest = 0;
    for (const QString &m : legend)
        widest = std::max(widest, fm.horizontalAdvance(labelOf(m)));
    const QSizeF box(widest + fm.height() * 3.5, lineH * legend.size() + fm.height() * 0.6);
    const QPointF at =
        metric == Metric::Recognition
            ? QPointF(plot.right() - box.width() - 10, plot.bottom() - box.height() - 10)
            : QPointF(plot.right() - box.width() - 10, plot.top() + 10);
    p.setPen(QPen(QColor(160, 160, 160), 1));
    p.setBrush(QColor(255, 255, 255, 230));
    p.drawRect(QRectF(at, box));
    for (int i = 0; i < legend.size(); ++i) {
        const double y = at.y() + fm.height() * 0.3 + lineH * i + lineH / 2;
        p.setPen(QPen(colourOf(legend[i]), legend[i] == QLatin1String("model") ? 3 : 2.5,
                      legend[i] == QLatin1String("model") ? Qt::SolidLine : Qt::DashLine));
        p.drawLine(QPointF(at.x() + 8, y), QPointF(at.x() + fm.height() * 2.5, y));
        p.setPen(Qt::black);
        p.drawText(QPointF(at.x() + fm.height() * 3, y + fm.ascent() / 2 - 1), labelOf(legend[i]));
    }
    if (result.recommended && metric == Metric::Recognition) {
        p.setPen(QPen(QColor(120, 120, 120), 1, Qt::DotLine));
        p.drawLine(QPointF(X(*result.recommended), plot.top()),
                   QPointF(X(*result.recommended), plot.bottom()));
        p.setPen(QColor(80, 80, 80));
        p.drawText(QPointF(X(*result.recommended) + 4, plot.top() + fm.height()),
                   QStringLiteral("recommended %1").arg(*result.recommended, 0, 'f', 2));
    }
    p.restore();
}

bool SweepPlot::savePng(const SweepResult &result, Metric metric, const QString &path, QSize size)
{
    QImage image(size, QImage::Format_ARGB32);
    image.fill(Qt::white);
    QPainter p(&image);
    render(p, QRectF(QPointF(0, 0), size), result, metric);
    p.end();
    return image.save(path, "PNG");
}

bool SweepPlot::saveSvg(const SweepResult &result, Metric metric, const QString &path, QSize size)
{
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    svg.setTitle(metric == Metric::Recognition ? QStringLiteral("Recognition rate")
                                               : QStringLiteral("Misidentification rate"));
    QPainter p;
    if (!p.begin(&svg))
        return false;
    render(p, QRectF(QPointF(0, 0), size), result, metric);
    return p.end();
}

bool SweepPlot::writeAll(const SweepResult &result, const QString &dir, QString *error)
{
    for (auto [metric, name] : {std::pair{Metric::Recognition, "recognition"},
                                std::pair{Metric::Misidentification, "misidentification"}}) {
        const QString base = QDir(dir).filePath(QString::fromLatin1(name));
        if (!savePng(result, metric, base + QStringLiteral(".png")) ||
            !saveSvg(result, metric, base + QStringLiteral(".svg"))) {
            if (error)
                *error = QStringLiteral("cannot write %1.png/.svg").arg(base);
            return false;
        }
    }
    return true;
}

} // namespace markerlabel
