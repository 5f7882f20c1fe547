#include "helpoverlay.h"

#include "shortcuts.h"

#include <QEvent>
#include <QKeyEvent>
#include <QPainter>

namespace markerlabel {

HelpOverlay::HelpOverlay(QWidget *parent)
    : QWidget(parent)
{
    setObjectName(QStringLiteral("helpOverlay"));
    setFocusPolicy(Qt::StrongFocus);
    hide();
    parent->installEventFilter(this);
}

QString HelpOverlay::text() const
{
    QStringList lines;
    for (const ShortcutSpec &spec : Shortcuts::specs()) {
        QStringList keys;
        for (const QKeySequence &k : Shortcuts::keys(spec.name))
            keys << k.toString(QKeySequence::NativeText);
        lines << QStringLiteral("%1\t%2").arg(keys.join(QStringLiteral(", ")), spec.text());
    }
    lines << tr("0–9\tType a new ID for the selected label (Enter applies, Esc cancels)");
    lines << tr("Mouse\tClick selects, drag moves, corner handles reshape, wheel zooms, drag the "
                "image to pan");
    return lines.join(u'\n');
}

void HelpOverlay::toggle()
{
    if (isVisible()) {
        hide();
        return;
    }
    setGeometry(parentWidget()->rect());
    raise();
    show();
    setFocus();
}

void HelpOverlay::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), QColor(0, 0, 0, 200));
    QFont title = font();
    title.setPointSizeF(title.pointSizeF() * 1.6);
    title.setBold(true);
    p.setPen(Qt::white);
    p.setFont(title);
    const int left = std::max(24, width() / 2 - 320);
    int y = 40 + QFontMetrics(title).ascent();
    p.drawText(left, y, tr("Keyboard"));
    p.setFont(font());
    const QFontMetrics metrics(font());
    y += metrics.height() * 2;
    for (const QString &line : text().split(u'\n')) {
        const QStringList parts = line.split(u'\t');
        p.setPen(QColor(46, 204, 113));
        p.drawText(left, y, parts.value(0));
        p.setPen(Qt::white);
        p.drawText(left + 200, y, parts.value(1));
        y += metrics.height() + 4;
    }
    p.setPen(QColor(180, 180, 180));
    p.drawText(left, y + metrics.height(),
               tr("Keys can be changed in Settings. Press any key to close."));
}

void HelpOverlay::keyPressEvent(QKeyEvent *)
{
    hide();
}
void HelpOverlay::mousePressEvent(QMouseEvent *)
{
    hide();
}

bool HelpOverlay::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == parentWidget() && event->type() == QEvent::Resize && isVisible())
        setGeometry(parentWidget()->rect());
    return QWidget::eventFilter(watched, event);
}

} // namespace markerlabel
