#include "canvas/legendwidget.h"

#include "review/framelistmodel.h"

#include <QHelpEvent>
#include <QPainter>
#include <QToolTip>

namespace markerlabel {

namespace {
constexpr int kSample = 34; // width of a line sample or square column
constexpr int kColumns = 2;
} // namespace

LegendWidget::LegendWidget(QWidget *parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("legend"));
    for (LabelStyle::Kind kind : LabelStyle::legendKinds()) {
        const LabelStyle::Look look = LabelStyle::look(kind);
        m_entries.append({look.name, look.meaning, look.colour, false, look.line});
    }
    for (const FrameListModel::StateLook &state : FrameListModel::stateLooks())
        m_entries.append({state.name, state.meaning, state.colour, true, Qt::SolidLine});
}

int LegendWidget::rowHeight() const
{
    return fontMetrics().height() + 4;
}

QRect LegendWidget::rowRect(int index) const
{
    const int labelRows = int(LabelStyle::legendKinds().size());
    // Label looks on the left column, frame squares on the right, each with its heading row.
    const bool square = index >= labelRows;
    const int row = (square ? index - labelRows : index) + 1;
    const int columnWidth = width() / kColumns;
    return QRect(square ? columnWidth : 0, row * rowHeight(), columnWidth, rowHeight());
}

QSize LegendWidget::sizeHint() const
{
    int widest = 0;
    for (const Entry &e : m_entries)
        widest = std::max(widest, fontMetrics().horizontalAdvance(e.name));
    const int rows =
        1 + int(std::max<qsizetype>(LabelStyle::legendKinds().size(),
                                    m_entries.size() - LabelStyle::legendKinds().size()));
    return QSize(kColumns * (kSample + 12 + widest), rows * rowHeight() + 4);
}

void LegendWidget::paintEvent(QPaintEvent *)
{
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    QFont bold = font();
    bold.setBold(true);
    painter.setFont(bold);
    painter.setPen(palette().color(QPalette::WindowText));
    const int columnWidth = width() / kColumns;
    painter.drawText(QRect(0, 0, columnWidth, rowHeight()), Qt::AlignVCenter, tr("Labels"));
    painter.drawText(QRect(columnWidth, 0, columnWidth, rowHeight()), Qt::AlignVCenter,
                     tr("Frames in the list"));
    painter.setFont(font());
    for (int i = 0; i < m_entries.size(); ++i) {
        const Entry &e = m_entries[i];
        const QRect r = rowRect(i);
        const QRect sample(r.left() + 2, r.top() + 2, kSample - 6, r.height() - 4);
        if (e.square) {
            const int side = sample.height() - 2;
            painter.setPen(Qt::NoPen);
            painter.setBrush(e.colour);
            painter.drawRect(
                QRect(sample.left() + (sample.width() - side) / 2, sample.top() + 1, side, side));
        } else {
            const QLineF line(sample.left(), sample.center().y(), sample.right(),
                              sample.center().y());
            painter.setPen(QPen(LabelStyle::haloFor(e.colour), 4.5, Qt::SolidLine, Qt::FlatCap));
            painter.drawLine(line);
            QPen pen(e.colour, 2.5, e.line, Qt::FlatCap);
            painter.setPen(pen);
            painter.drawLine(line);
        }
        painter.setPen(palette().color(QPalette::WindowText));
        painter.drawText(r.adjusted(kSample + 4, 0, 0, 0), Qt::AlignVCenter, e.name);
    }
}

bool LegendWidget::event(QEvent *event)
{
    if (event->type() == QEvent::ToolTip) {
        const auto *help = static_cast<QHelpEvent *>(event);
        for (int i = 0; i < m_entries.size(); ++i)
            if (rowRect(i).contains(help->pos())) {
                QToolTip::showText(help->globalPos(), m_entries[i].meaning, this, rowRect(i));
                return true;
            }
        QToolTip::hideText();
        event->ignore();
        return true;
    }
    return QWidget::event(event);
}

} // namespace markerlabel
