#pragma once

#include "bag/rosbag.h"

#include <QDialog>
#include <QHash>

class QTreeWidget;
class QPushButton;

namespace markerlabel {

// The image topics found in the bags about to be imported, one checkbox each (all readable ones
// ticked); the window imports the ticked ones. Topics that cannot be read are shown, greyed,
// with the reason.
class BagTopicDialog : public QDialog
{
    Q_OBJECT
public:
    explicit BagTopicDialog(const QList<BagListing> &bags, QWidget *parent = nullptr);
    // Absolute bag path -> the ticked topics.
    QHash<QString, QStringList> chosenTopics() const;
    void setChecked(const QString &bagPath, const QString &topic, bool checked); // for tests

private:
    void updateImportButton();
    QTreeWidget *m_tree;
    QPushButton *m_import = nullptr;
};

} // namespace markerlabel
