#include "dialogs/settingsdialog.h"

#include "shortcuts.h"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace markerlabel {

SettingsDialog::SettingsDialog(QWidget *parent)
    : QDialog(parent)
    , m_table(new QTableWidget(int(Shortcuts::specs().size()), 2, this))
{
    setWindowTitle(tr("Settings"));
    setObjectName(QStringLiteral("settingsDialog"));
    m_table->setHorizontalHeaderLabels({tr("Command"), tr("Key")});
    m_table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    for (int row = 0; row < Shortcuts::specs().size(); ++row) {
        const ShortcutSpec &spec = Shortcuts::specs()[row];
        auto *item = new QTableWidgetItem(spec.text);
        item->setFlags(Qt::ItemIsEnabled);
        m_table->setItem(row, 0, item);
        const QList<QKeySequence> keys = Shortcuts::keys(spec.name);
        auto *edit = new QKeySequenceEdit(keys.value(0), m_table);
        edit->setObjectName(spec.name);
        m_table->setCellWidget(row, 1, edit);
    }
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel | QDialogButtonBox::RestoreDefaults, this);
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
        save();
        accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(buttons->button(QDialogButtonBox::RestoreDefaults), &QPushButton::clicked, this, [this] {
        for (int row = 0; row < Shortcuts::specs().size(); ++row)
            static_cast<QKeySequenceEdit *>(m_table->cellWidget(row, 1))
                ->setKeySequence(Shortcuts::specs()[row].defaults.value(0));
    });
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Click a key field and press the new key. The first key of each command is shown."), this));
    layout->addWidget(m_table);
    layout->addWidget(buttons);
    resize(560, 620);
}

void SettingsDialog::save()
{
    for (int row = 0; row < Shortcuts::specs().size(); ++row) {
        const ShortcutSpec &spec = Shortcuts::specs()[row];
        const QKeySequence chosen = static_cast<QKeySequenceEdit *>(m_table->cellWidget(row, 1))->keySequence();
        QList<QKeySequence> keys = Shortcuts::keys(spec.name);
        if (!keys.isEmpty() && keys.first() == chosen)
            continue; // unchanged: keep the alternates too
        Shortcuts::setKeys(spec.name, chosen.isEmpty() ? QList<QKeySequence>{} : QList<QKeySequence>{chosen});
    }
}

} // namespace markerlabel
