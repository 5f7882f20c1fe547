#pragma once

#include <QDialog>

class QTableWidget;

namespace markerlabel {

// Lets a person change the review keys; saved to QSettings when accepted.
class SettingsDialog : public QDialog
{
    Q_OBJECT
public:
    explicit SettingsDialog(QWidget *parent = nullptr);
    void save();

private:
    QTableWidget *m_table;
};

} // namespace markerlabel
