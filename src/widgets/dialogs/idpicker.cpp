#include "dialogs/idpicker.h"

#include <QGuiApplication>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QScreen>
#include <QVBoxLayout>

namespace markerlabel {

IdPicker::IdPicker(const MarkerSet &markers, QWidget *parent)
    : QDialog(parent)
    , m_markers(markers)
    , m_input(new QLineEdit(this))
    , m_list(new QListWidget(this))
{
    setWindowTitle(tr("Marker ID"));
    setObjectName(QStringLiteral("idPicker"));
    m_input->setObjectName(QStringLiteral("idPickerInput"));
    m_input->setPlaceholderText(tr("ID or name, e.g. 101 or C-CS1"));
    m_list->setObjectName(QStringLiteral("idPickerList"));
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Type an ID or part of a name; Enter picks."), this));
    layout->addWidget(m_input);
    layout->addWidget(m_list);
    for (const MarkerClass &c : m_markers.classes()) {
        auto *item = new QListWidgetItem(c.name == QString::number(c.markerId)
                                             ? QString::number(c.markerId)
                                             : QStringLiteral("%1  %2").arg(c.markerId).arg(c.name),
                                         m_list);
        item->setData(Qt::UserRole, c.markerId);
    }
    m_list->setCurrentRow(0);
    connect(m_input, &QLineEdit::textChanged, this, &IdPicker::filter);
    connect(m_input, &QLineEdit::returnPressed, this, &IdPicker::takeCurrent);
    connect(m_list, &QListWidget::itemActivated, this, &IdPicker::takeCurrent);
    m_input->installEventFilter(this);
    resize(320, 420);
}

void IdPicker::setInitialText(const QString &text)
{
    m_input->setText(text);
    m_input->setFocus();
}

void IdPicker::setCurrentId(int markerId)
{
    for (int i = 0; i < m_list->count(); ++i)
        if (m_list->item(i)->data(Qt::UserRole).toInt() == markerId) {
            m_list->setCurrentRow(i);
            m_list->scrollToItem(m_list->item(i));
            return;
        }
}

void IdPicker::placeBeside(const QRect &global)
{
    const QScreen *screen = QGuiApplication::screenAt(global.center());
    const QRect area =
        screen ? screen->availableGeometry() : QRect(QPoint(0, 0), QSize(1 << 20, 1 << 20));
    const QSize size = frameGeometry().size().expandedTo(sizeHint());
    const int gap = 12;
    QPoint at(global.right() + gap, global.top());
    if (at.x() + size.width() > area.right())
        at.setX(global.left() - gap - size.width());
    if (at.x() < area.left()) { // no room on either side: below, or above
        at = QPoint(global.left(), global.bottom() + gap);
        if (at.y() + size.height() > area.bottom())
            at.setY(global.top() - gap - size.height());
    }
    at.setY(std::clamp(at.y(), area.top(), std::max(area.top(), area.bottom() - size.height())));
    at.setX(std::clamp(at.x(), area.left(), std::max(area.left(), area.right() - size.width())));
    move(at);
}

void IdPicker::filter(const QString &text)
{
    const QString needle = text.trimmed();
    int first = -1;
    for (int i = 0; i < m_list->count(); ++i) {
        QListWidgetItem *item = m_list->item(i);
        const QString id = QString::number(item->data(Qt::UserRole).toInt());
        const bool match = needle.isEmpty() || id.startsWith(needle) ||
                           item->text().contains(needle, Qt::CaseInsensitive);
        item->setHidden(!match);
        if (match && first < 0)
            first = i;
        // An exact ID wins over entries that merely start with it.
        if (id == needle)
            first = i;
    }
    if (first >= 0)
        m_list->setCurrentRow(first);
}

void IdPicker::takeCurrent()
{
    QListWidgetItem *item = m_list->currentItem();
    if (!item || item->isHidden())
        return;
    emit picked(item->data(Qt::UserRole).toInt());
    accept();
}

bool IdPicker::eventFilter(QObject *watched, QEvent *event)
{
    // Up/Down in the text field walk the list, so hands stay on the keyboard.
    if (watched == m_input && event->type() == QEvent::KeyPress) {
        const int key = static_cast<QKeyEvent *>(event)->key();
        if (key == Qt::Key_Down || key == Qt::Key_Up) {
            int row = m_list->currentRow();
            do {
                row += key == Qt::Key_Down ? 1 : -1;
            } while (row >= 0 && row < m_list->count() && m_list->item(row)->isHidden());
            if (row >= 0 && row < m_list->count())
                m_list->setCurrentRow(row);
            return true;
        }
    }
    return QDialog::eventFilter(watched, event);
}

} // namespace markerlabel
