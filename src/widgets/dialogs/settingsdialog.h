#pragma once

#include <QDialog>

class QComboBox;
class QDoubleSpinBox;
class QSpinBox;
class QTableWidget;

namespace markerlabel {

// The person's preferences, saved to QSettings when accepted: review keys, the detector defaults
// for new projects, and the colour theme (applied at once).
class SettingsDialog : public QDialog
{
    Q_OBJECT
public:
    explicit SettingsDialog(QWidget *parent = nullptr);
    void save();

private:
    QWidget *buildKeysPage();
    QWidget *buildDetectionPage();
    QWidget *buildAppearancePage();
    void restoreDefaults();

    QTableWidget *m_table = nullptr;
    QComboBox *m_passes = nullptr;
    QSpinBox *m_minSide = nullptr;
    QDoubleSpinBox *m_lowSharpness = nullptr;
    QComboBox *m_theme = nullptr;
};

} // namespace markerlabel
