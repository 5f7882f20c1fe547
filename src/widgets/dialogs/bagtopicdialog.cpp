#include "dialogs/bagtopicdialog.h"

#include <QDialogButtonBox>
#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace markerlabel {

namespace {
constexpr int kBagRole = Qt::UserRole;
constexpr int kTopicRole = Qt::UserRole + 1;
} // namespace

BagTopicDialog::BagTopicDialog(const QList<BagListing> &bags, QWidget *parent)
    : QDialog(parent)
    , m_tree(new QTreeWidget(this))
{
    setWindowTitle(tr("Choose Image Topics"));
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(new QLabel(tr("Which camera topics should be imported?"), this));
    m_tree->setColumnCount(4);
    m_tree->setHeaderLabels({tr("Topic"), tr("Encoding"), tr("Frames"), tr("Size")});
    m_tree->setRootIsDecorated(bags.size() > 1);
    for (const BagListing &bag : bags) {
        QTreeWidgetItem *parentItem = m_tree->invisibleRootItem();
        if (bags.size() > 1) {
            parentItem = new QTreeWidgetItem(m_tree, {QFileInfo(bag.bagPath).fileName()});
            parentItem->setToolTip(0, bag.bagPath);
            parentItem->setExpanded(true);
        }
        for (const BagTopicInfo &t : bag.topics) {
            if (!t.image)
                continue;
            auto *item = new QTreeWidgetItem(
                parentItem,
                {t.name, t.encoding, QString::number(t.messageCount),
                 t.width > 0 ? QStringLiteral("%1×%2").arg(t.width).arg(t.height) : QString()});
            item->setData(0, kBagRole, bag.bagPath);
            item->setData(0, kTopicRole, t.name);
            item->setToolTip(0, t.problem.isEmpty() ? t.type : t.problem);
            item->setCheckState(0, t.problem.isEmpty() ? Qt::Checked : Qt::Unchecked);
            if (!t.problem.isEmpty())
                item->setFlags(item->flags() & ~Qt::ItemIsEnabled);
        }
    }
    m_tree->expandAll();
    m_tree->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    layout->addWidget(m_tree);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Cancel, this);
    m_import = buttons->addButton(tr("Import"), QDialogButtonBox::AcceptRole);
    m_import->setDefault(true);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_tree, &QTreeWidget::itemChanged, this, &BagTopicDialog::updateImportButton);
    layout->addWidget(buttons);
    resize(640, 320);
    updateImportButton();
}

QHash<QString, QStringList> BagTopicDialog::chosenTopics() const
{
    QHash<QString, QStringList> chosen;
    for (QTreeWidgetItemIterator it(m_tree); *it; ++it) {
        const QString bag = (*it)->data(0, kBagRole).toString();
        if (bag.isEmpty())
            continue;
        chosen[bag]; // a bag with nothing ticked imports nothing
        if ((*it)->checkState(0) == Qt::Checked)
            chosen[bag] << (*it)->data(0, kTopicRole).toString();
    }
    return chosen;
}

void BagTopicDialog::setChecked(const QString &bagPath, const QString &topic, bool checked)
{
    for (QTreeWidgetItemIterator it(m_tree); *it; ++it)
        if ((*it)->data(0, kBagRole).toString() == bagPath &&
            (*it)->data(0, kTopicRole).toString() == topic)
            (*it)->setCheckState(0, checked ? Qt::Checked : Qt::Unchecked);
}

void BagTopicDialog::updateImportButton()
{
    bool any = false;
    for (const QStringList &topics : chosenTopics())
        any = any || !topics.isEmpty();
    m_import->setEnabled(any);
}

} // namespace markerlabel
