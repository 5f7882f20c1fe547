#include "labelpanel.h"

#include "canvas/labelstyle.h"

#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QPainter>
#include <QTableWidget>
#include <QVBoxLayout>

namespace markerlabel {

namespace {
enum Column {
    IdColumn,
    NameColumn,
    StatusColumn,
    SourceColumn,
    PassColumn,
    SizeColumn,
    ColumnCount
};

// A small sample of the label's line, as the canvas draws it.
QIcon lineIcon(const Label &label)
{
    QPixmap pixmap(22, 12);
    pixmap.fill(Qt::transparent);
    QPainter painter(&pixmap);
    const LabelStyle::Kind kind = LabelStyle::kindOf(label);
    painter.setPen(QPen(LabelStyle::haloFor(LabelStyle::look(kind).colour), 5));
    painter.drawLine(1, 6, 21, 6);
    painter.setPen(LabelStyle::pen(kind, 3));
    painter.drawLine(1, 6, 21, 6);
    return QIcon(pixmap);
}
} // namespace

LabelPanel::LabelPanel(QWidget *parent)
    : QWidget(parent)
    , m_table(new QTableWidget(0, ColumnCount, this))
{
    setObjectName(QStringLiteral("labelPanel"));
    m_table->setObjectName(QStringLiteral("labelTable"));
    m_table->setHorizontalHeaderLabels(
        {tr("ID"), tr("Name"), tr("Status"), tr("Source"), tr("Pass"), tr("Side")});
    m_table->verticalHeader()->hide();
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->setTabKeyNavigation(false);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->horizontalHeader()->setSectionResizeMode(
        PassColumn, QHeaderView::Stretch); // the long one gives way
    m_table->setMinimumWidth(360);
    m_table->setWordWrap(false);
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(m_table);
    connect(m_table, &QTableWidget::currentCellChanged, this, [this](int row) {
        if (!m_updating)
            emit labelSelected(m_ids.value(row, 0));
    });
    connect(m_table, &QTableWidget::cellDoubleClicked, this,
            [this](int row) { emit labelActivated(m_ids.value(row, 0)); });
}

void LabelPanel::setLabels(const QList<Label> &labels, const MarkerSet &markers, int ignoredMarkers)
{
    const qint64 keep = selectedLabelId();
    m_updating = true;
    m_ids.clear();
    m_table->clearContents();
    m_table->setRowCount(int(labels.size()));
    for (int row = 0; row < labels.size(); ++row) {
        const Label &l = labels[row];
        m_ids << l.id;
        const std::optional<MarkerClass> cls = markers.classFor(l.markerId);
        const LabelStyle::Look look = LabelStyle::lookFor(l);
        QString origin = keyword(l.source);
        if (l.source == LabelSource::Aruco)
            origin = tr("ArUco");
        if (l.source == LabelSource::Model)
            origin = tr("model %1").arg(l.confidence, 0, 'f', 2);
        const QRectF box = boundingBox(l.corners);
        const QStringList cells{QString::number(l.markerId),
                                cls ? cls->name : tr("(not in the set)"),
                                look.name,
                                origin,
                                l.source == LabelSource::Model
                                    ? QStringLiteral("%1, %2").arg(l.model, keyword(l.check))
                                    : QString(l.pass).replace(u'+', QStringLiteral(", ")),
                                QString::number(std::min(box.width(), box.height()), 'f', 0)};
        for (int c = 0; c < ColumnCount; ++c) {
            auto *item = new QTableWidgetItem(cells[c]);
            item->setToolTip(c == StatusColumn ? look.meaning : cells[c]);
            if (c == IdColumn)
                item->setIcon(lineIcon(l));
            m_table->setItem(row, c, item);
        }
    }
    if (ignoredMarkers > 0)
        m_table->setToolTip(tr("%n marker(s) outside the marker set, drawn grey on the frame",
                               nullptr, ignoredMarkers));
    else
        m_table->setToolTip(QString());
    m_updating = false;
    selectLabel(keep);
}

void LabelPanel::selectLabel(qint64 labelId)
{
    m_updating = true;
    const int row = rowOf(labelId);
    if (row >= 0)
        m_table->setCurrentCell(row, IdColumn);
    else {
        m_table->clearSelection();
        m_table->setCurrentCell(-1, -1);
    }
    m_updating = false;
}

qint64 LabelPanel::selectedLabelId() const
{
    return m_ids.value(m_table->currentRow(), 0);
}

int LabelPanel::rowOf(qint64 labelId) const
{
    return labelId ? int(m_ids.indexOf(labelId)) : -1;
}

} // namespace markerlabel
