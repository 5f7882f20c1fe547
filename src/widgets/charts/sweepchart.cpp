#include "charts/sweepchart.h"

#include <QChart>
#include <QChartView>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsScene>
#include <QHBoxLayout>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QListWidget>
#include <QPushButton>
#include <QSaveFile>
#include <QScatterSeries>
#include <QSvgGenerator>
#include <QToolTip>
#include <QVBoxLayout>
#include <QValueAxis>

namespace markerlabel {

namespace {
QString methodLabel(const QString &method)
{
    if (method == QLatin1String("model"))
        return SweepChart::tr("YOLO model");
    if (method == QLatin1String("opencv_default"))
        return SweepChart::tr("OpenCV, default parameters");
    return SweepChart::tr("OpenCV, robust passes");
}
} // namespace

SweepChart::SweepChart(QWidget *parent)
    : QWidget(parent)
    , m_hover(new QLabel(this))
    , m_recommendation(new QLabel(this))
    , m_legend(new QLabel(this))
    , m_modelBetter(new QListWidget(this))
    , m_openCvBetter(new QListWidget(this))
{
    setObjectName(QStringLiteral("sweepChart"));
    m_hover->setObjectName(QStringLiteral("sweepHover"));
    m_legend->setObjectName(QStringLiteral("sweepLegend"));
    m_legend->setWordWrap(true); // a narrow window wraps the legend instead of cutting it
    m_modelBetter->setObjectName(QStringLiteral("modelBetter"));
    m_openCvBetter->setObjectName(QStringLiteral("openCvBetter"));
    auto *charts = new QHBoxLayout;
    for (int i = 0; i < 2; ++i) {
        auto *view = new QChartView(new QChart, this);
        view->setRenderHint(QPainter::Antialiasing);
        view->setMinimumSize(420, 320);
        charts->addWidget(view);
        m_views << view;
    }
    auto *png = new QPushButton(tr("Save PNG and SVG…"), this);
    auto *csv = new QPushButton(tr("Save CSV…"), this);
    connect(png, &QPushButton::clicked, this, [this] {
        const QString base =
            QFileDialog::getSaveFileName(this, tr("Save Plots"), QStringLiteral("sweep"));
        QString error;
        if (!base.isEmpty() && !saveImages(base, &error))
            m_hover->setText(error);
    });
    connect(csv, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Save CSV"), QStringLiteral("sweep.csv"), tr("CSV (*.csv)"));
        QString error;
        if (!path.isEmpty() && !saveCsv(path, &error))
            m_hover->setText(error);
    });
    for (QListWidget *list : {m_modelBetter, m_openCvBetter})
        connect(list, &QListWidget::itemActivated, this,
                [this](QListWidgetItem *item) { emit frameActivated(item->text()); });
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_hover, 1);
    buttons->addWidget(png);
    buttons->addWidget(csv);
    auto *lists = new QHBoxLayout;
    auto *left = new QVBoxLayout;
    left->addWidget(
        new QLabel(tr("Model right, OpenCV missed (double-click opens the frame):"), this));
    left->addWidget(m_modelBetter);
    auto *right = new QVBoxLayout;
    right->addWidget(new QLabel(tr("OpenCV right, model missed:"), this));
    right->addWidget(m_openCvBetter);
    lists->addLayout(left);
    lists->addLayout(right);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(m_recommendation);
    layout->addLayout(charts, 3);
    layout->addWidget(m_legend);
    layout->addLayout(buttons);
    layout->addLayout(lists, 1);
}

void SweepChart::setResult(const SweepResult &result)
{
    m_result = result;
    rebuild();
}

QString SweepChart::hoverText() const
{
    return m_hover->text();
}

QString SweepChart::legendText() const
{
    return m_legend->text();
}

namespace {
constexpr int kSavedWidth = 1000; // saved plots have one size, whatever the window's
constexpr int kSavedHeight = 680;
const QColor kModelColour(31, 119, 180);
const QColor kDefaultColour(214, 39, 40);
const QColor kRobustColour(44, 160, 44);
} // namespace

QChart *SweepChart::makeChart(int metric, bool withLegend) const
{
    const QStringList titles{tr("Recognition rate"), tr("Misidentification rate")};
    QList<double> thresholds;
    for (const SweepRow &r : m_result.rows)
        if (r.threshold)
            thresholds << *r.threshold;
    const double xMin = thresholds.isEmpty() ? 0.3 : thresholds.first(),
                 xMax = thresholds.isEmpty() ? 0.8 : thresholds.last();
    const double step =
        thresholds.size() >= 2 ? (xMax - xMin) / double(thresholds.size() - 1) : 0.1;
    auto *chart = new QChart;
    chart->setTitle(tr("<b>%1</b> vs confidence threshold").arg(titles[metric]));
    auto *x = new QValueAxis;
    // Half a step of room on both sides and a little above 100 %: points at the ends are drawn
    // whole, not cut by the plot's edge; the grid still has a line at every threshold.
    x->setRange(xMin - step / 2, xMax + step / 2);
    x->setTickType(QValueAxis::TicksDynamic);
    x->setTickAnchor(xMin);
    x->setTickInterval(step);
    x->setTitleText(tr("confidence threshold"));
    x->setLabelFormat(QStringLiteral("%.2f"));
    auto *y = new QValueAxis;
    y->setRange(-4, 104);
    y->setTickType(QValueAxis::TicksDynamic);
    y->setTickAnchor(0);
    y->setTickInterval(20);
    y->setTitleText(tr("%1 (%)").arg(titles[metric].toLower()));
    y->setLabelFormat(QStringLiteral("%d"));
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    auto value = [&](const MatchCounts &c) {
        return 100.0 * (metric == 0 ? c.recognitionRate() : c.misidentificationRate());
    };
    auto *curve = new QLineSeries;
    curve->setName(methodLabel(QStringLiteral("model")));
    curve->setPointsVisible(true);
    curve->setPen(QPen(kModelColour, 3));
    for (const SweepRow &r : m_result.rows)
        if (r.threshold)
            curve->append(*r.threshold, value(r.counts));
    chart->addSeries(curve);
    curve->attachAxis(x);
    curve->attachAxis(y);
    for (const SweepRow &r : m_result.rows) {
        if (r.threshold)
            continue;
        auto *line = new QLineSeries;
        line->setName(tr("%1 (%2 %)").arg(methodLabel(r.method)).arg(value(r.counts), 0, 'f', 1));
        line->setPen(
            QPen(r.method == QLatin1String("opencv_default") ? kDefaultColour : kRobustColour, 2.5,
                 Qt::DashLine));
        line->append(xMin - step / 2, value(r.counts));
        line->append(xMax + step / 2, value(r.counts));
        chart->addSeries(line);
        line->attachAxis(x);
        line->attachAxis(y);
    }
    // In the window one legend under both charts says it all; a saved plot stands alone.
    chart->legend()->setVisible(withLegend);
    if (withLegend) {
        chart->legend()->setAlignment(Qt::AlignBottom);
        chart->legend()->setShowToolTips(true);
    }
    return chart;
}

void SweepChart::rebuild()
{
    const QStringList titles{tr("Recognition rate"), tr("Misidentification rate")};
    for (int metric = 0; metric < 2; ++metric) {
        QChart *chart = makeChart(metric, false);
        QChart *old = m_views[metric]->chart();
        m_views[metric]->setChart(
            chart); // the view releases the chart it showed, without deleting it
        delete old;
        auto *curve = qobject_cast<QLineSeries *>(chart->series().value(0));
        const QString title = titles[metric];
        connect(
            curve, &QLineSeries::hovered, this, [this, title](const QPointF &point, bool state) {
                if (!state)
                    return;
                // The row under the cursor: its counts say how the rate came about.
                for (const SweepRow &r : m_result.rows) {
                    if (r.threshold && std::abs(*r.threshold - point.x()) < 0.026) {
                        m_hover->setText(tr("threshold %1: %2 %3 % (correct %4, wrong ID %5, false "
                                            "%6, missed %7, of %8 markers, %9 detections)")
                                             .arg(*r.threshold, 0, 'f', 2)
                                             .arg(title.toLower())
                                             .arg(point.y(), 0, 'f', 1)
                                             .arg(r.counts.correct)
                                             .arg(r.counts.wrongId)
                                             .arg(r.counts.falseDetections)
                                             .arg(r.counts.missed)
                                             .arg(r.counts.groundTruth)
                                             .arg(r.counts.detections));
                        QToolTip::showText(QCursor::pos(), m_hover->text());
                        return;
                    }
                }
            });
    }
    QStringList entries{tr("<span style='color:%1'>━━●━━</span> %2")
                            .arg(kModelColour.name(), methodLabel(QStringLiteral("model")))};
    for (const SweepRow &r : m_result.rows) {
        if (r.threshold)
            continue;
        const QColor colour =
            r.method == QLatin1String("opencv_default") ? kDefaultColour : kRobustColour;
        entries
            << tr("<span style='color:%1'>╍╍╍╍</span> %2: recognition %3 %, misidentification %4 %")
                   .arg(colour.name(), methodLabel(r.method))
                   .arg(100.0 * r.counts.recognitionRate(), 0, 'f', 1)
                   .arg(100.0 * r.counts.misidentificationRate(), 0, 'f', 1);
    }
    m_legend->setText(entries.join(QStringLiteral("&nbsp;&nbsp;&nbsp; ")));
    m_recommendation->setText(
        m_result.recommended ? tr("<b>Recommended threshold: %1</b> (%2), on %3 frames.")
                                   .arg(*m_result.recommended, 0, 'f', 2)
                                   .arg(m_result.recommendation)
                                   .arg(m_result.frames)
                             : tr("No threshold recommended: %1.").arg(m_result.recommendation));
    m_modelBetter->clear();
    m_modelBetter->addItems(m_result.modelRightOpencvMissed);
    m_openCvBetter->clear();
    m_openCvBetter->addItems(m_result.opencvRightModelMissed);
}

bool SweepChart::saveImages(const QString &basePath, QString *error) const
{
    const QStringList names{QStringLiteral("recognition"), QStringLiteral("misidentification")};
    QStringList written;
    for (int i = 0; i < m_views.size(); ++i) {
        const QString base = QStringLiteral("%1-%2").arg(basePath, names[i]);
        // A chart of its own at a fixed size, with its legend: nothing elided, the same picture
        // from a small window and a large one.
        QGraphicsScene scene;
        QChart *chart = makeChart(i, true);
        scene.addItem(chart); // the scene owns it now
        chart->setGeometry(0, 0, kSavedWidth, kSavedHeight);
        chart->setBackgroundRoundness(0);
        QImage image(kSavedWidth, kSavedHeight, QImage::Format_ARGB32);
        image.fill(Qt::white);
        {
            QPainter painter(&image);
            painter.setRenderHint(QPainter::Antialiasing);
            scene.render(&painter, QRectF(0, 0, kSavedWidth, kSavedHeight),
                         QRectF(0, 0, kSavedWidth, kSavedHeight));
        }
        if (!image.save(base + QStringLiteral(".png"))) {
            if (error)
                *error = tr("cannot write %1.png").arg(base);
            return false;
        }
        QSvgGenerator svg;
        svg.setFileName(base + QStringLiteral(".svg"));
        svg.setSize(QSize(kSavedWidth, kSavedHeight));
        svg.setViewBox(QRect(0, 0, kSavedWidth, kSavedHeight));
        QPainter painter(&svg);
        scene.render(&painter, QRectF(0, 0, kSavedWidth, kSavedHeight),
                     QRectF(0, 0, kSavedWidth, kSavedHeight));
        painter.end();
        if (!QFileInfo::exists(base + QStringLiteral(".svg"))) {
            if (error)
                *error = tr("cannot write %1.svg").arg(base);
            return false;
        }
        written << QFileInfo(base).fileName() + QStringLiteral(".png/.svg");
    }
    m_hover->setText(
        tr("Saved %1 in %2.").arg(written.join(tr(" and ")), QFileInfo(basePath).absolutePath()));
    return true;
}

bool SweepChart::saveCsv(const QString &path, QString *error) const
{
    QSaveFile file(path);
    const QByteArray bytes = Sweep::toCsv(m_result).toUtf8();
    if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size() || !file.commit()) {
        if (error)
            *error = tr("cannot write %1: %2").arg(path, file.errorString());
        return false;
    }
    m_hover->setText(tr("Saved %1.").arg(QFileInfo(path).absoluteFilePath()));
    return true;
}

} // namespace markerlabel
