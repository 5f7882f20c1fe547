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

namespace {
// One chart drawn into `area`: the coordinate mapping and the parts, each a method.
class PlotPainter
{
public:
    PlotPainter(QPainter &p, const QRectF &area, const QFont &font, const QList<double> &thresholds)
        : m_p(p)
        , m_area(area)
        , m_fm(font)
        , m_plot(area.adjusted(m_fm.height() * 4.5, m_fm.height() * 3.2, -m_fm.height() * 1.5,
                               -m_fm.height() * 3.5))
        , m_thresholds(thresholds)
    {
        m_xMin = thresholds.isEmpty() ? 0.3 : thresholds.first();
        m_xMax =
            thresholds.isEmpty() || thresholds.last() <= m_xMin ? m_xMin + 0.5 : thresholds.last();
        m_pad = (m_xMax - m_xMin) * 0.04;
    }

    double x(double t) const
    {
        return m_plot.left() +
               (t - (m_xMin - m_pad)) / (m_xMax - m_xMin + 2 * m_pad) * m_plot.width();
    }
    double y(double v) const { return m_plot.bottom() - v / 100.0 * m_plot.height(); }

    void drawTitle(const QString &title, const QFont &titleFont)
    {
        const double h = m_fm.height();
        m_p.setFont(titleFont);
        m_p.setPen(Qt::black);
        m_p.drawText(QRectF(m_area.left(), m_area.top() + h * 0.5, m_area.width(), h * 2),
                     Qt::AlignCenter, title);
    }

    void drawAxes(const QString &yLabel)
    {
        const double h = m_fm.height();
        for (int v = 0; v <= 100; v += 10) {
            m_p.setPen(QPen(QColor(225, 225, 225), 1));
            m_p.drawLine(QPointF(m_plot.left(), y(v)), QPointF(m_plot.right(), y(v)));
            m_p.setPen(Qt::black);
            m_p.drawText(QRectF(m_plot.left() - h * 3, y(v) - h / 2, h * 2.6, h),
                         Qt::AlignRight | Qt::AlignVCenter, QString::number(v));
        }
        for (double t : m_thresholds) {
            m_p.setPen(QPen(QColor(235, 235, 235), 1));
            m_p.drawLine(QPointF(x(t), m_plot.top()), QPointF(x(t), m_plot.bottom()));
            m_p.setPen(Qt::black);
            m_p.drawText(QRectF(x(t) - h * 2, m_plot.bottom() + 4, h * 4, h), Qt::AlignCenter,
                         QString::number(t, 'f', 2));
        }
        m_p.setPen(QPen(Qt::black, 1.5));
        m_p.drawRect(m_plot);
        m_p.drawText(QRectF(m_plot.left(), m_plot.bottom() + h * 1.6, m_plot.width(), h * 1.4),
                     Qt::AlignCenter, QStringLiteral("confidence threshold"));
        m_p.save();
        m_p.translate(m_area.left() + h * 1.1, m_plot.center().y());
        m_p.rotate(-90);
        m_p.drawText(QRectF(-m_plot.height() / 2, -h, m_plot.height(), h * 1.6), Qt::AlignCenter,
                     yLabel);
        m_p.restore();
    }

    // Baselines as dashed lines across, the model as a curve with points; returns the methods
    // drawn, model first.
    QStringList drawLines(const SweepResult &result, SweepPlot::Metric metric)
    {
        QStringList drawn;
        for (const SweepRow &r : result.rows) {
            if (r.threshold)
                continue;
            m_p.setPen(QPen(colourOf(r.method), 2.5, Qt::DashLine));
            m_p.drawLine(QPointF(m_plot.left(), y(valueOf(r.counts, metric))),
                         QPointF(m_plot.right(), y(valueOf(r.counts, metric))));
            drawn << r.method;
        }
        QPainterPath curve;
        bool first = true;
        for (const SweepRow &r : result.rows) {
            if (!r.threshold)
                continue;
            const QPointF pt(x(*r.threshold), y(valueOf(r.counts, metric)));
            first ? curve.moveTo(pt) : curve.lineTo(pt);
            first = false;
        }
        if (first)
            return drawn;
        m_p.setPen(QPen(colourOf(QStringLiteral("model")), 3));
        m_p.setBrush(Qt::NoBrush);
        m_p.drawPath(curve);
        m_p.setBrush(colourOf(QStringLiteral("model")));
        for (const SweepRow &r : result.rows)
            if (r.threshold)
                m_p.drawEllipse(QPointF(x(*r.threshold), y(valueOf(r.counts, metric))), 5, 5);
        drawn.prepend(QStringLiteral("model"));
        return drawn;
    }

    // In the corner where the curves are least likely to be (top right for misidentification,
    // bottom right for recognition).
    void drawLegend(const QStringList &methods, SweepPlot::Metric metric)
    {
        const double h = m_fm.height(), lineH = h * 1.3;
        double widest = 0;
        for (const QString &m : methods)
            widest = std::max(widest, m_fm.horizontalAdvance(labelOf(m)));
        const QSizeF box(widest + h * 3.5, lineH * methods.size() + h * 0.6);
        const QPointF at =
            metric == SweepPlot::Metric::Recognition
                ? QPointF(m_plot.right() - box.width() - 10, m_plot.bottom() - box.height() - 10)
                : QPointF(m_plot.right() - box.width() - 10, m_plot.top() + 10);
        m_p.setPen(QPen(QColor(160, 160, 160), 1));
        m_p.setBrush(QColor(255, 255, 255, 230));
        m_p.drawRect(QRectF(at, box));
        for (int i = 0; i < methods.size(); ++i) {
            const double rowY = at.y() + h * 0.3 + lineH * i + lineH / 2;
            const bool model = methods[i] == QLatin1String("model");
            m_p.setPen(
                QPen(colourOf(methods[i]), model ? 3 : 2.5, model ? Qt::SolidLine : Qt::DashLine));
            m_p.drawLine(QPointF(at.x() + 8, rowY), QPointF(at.x() + h * 2.5, rowY));
            m_p.setPen(Qt::black);
            m_p.drawText(QPointF(at.x() + h * 3, rowY + m_fm.ascent() / 2 - 1),
                         labelOf(methods[i]));
        }
    }

    void drawRecommended(double threshold)
    {
        m_p.setPen(QPen(QColor(120, 120, 120), 1, Qt::DotLine));
        m_p.drawLine(QPointF(x(threshold), m_plot.top()), QPointF(x(threshold), m_plot.bottom()));
        m_p.setPen(QColor(80, 80, 80));
        m_p.drawText(QPointF(x(threshold) + 4, m_plot.top() + m_fm.height()),
                     QStringLiteral("recommended %1").arg(threshold, 0, 'f', 2));
    }

private:
    QPainter &m_p;
    const QRectF m_area;
    const QFontMetricsF m_fm;
    const QRectF m_plot;
    const QList<double> m_thresholds;
    double m_xMin = 0, m_xMax = 1, m_pad = 0;
};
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
    const bool recognition = metric == Metric::Recognition;
    QList<double> thresholds;
    for (const SweepRow &r : result.rows)
        if (r.threshold)
            thresholds << *r.threshold;
    PlotPainter plot(p, area, font, thresholds);
    plot.drawTitle(recognition ? QStringLiteral("Recognition rate vs confidence threshold")
                               : QStringLiteral("Misidentification rate vs confidence threshold"),
                   titleFont);
    p.setFont(font);
    plot.drawAxes(recognition ? QStringLiteral("recognition rate (%)")
                              : QStringLiteral("misidentification rate (%)"));
    plot.drawLegend(plot.drawLines(result, metric), metric);
    if (result.recommended && recognition)
        plot.drawRecommended(*result.recommended);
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
