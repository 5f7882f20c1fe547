#pragma once

#include "jobs/assistjob.h"

#include <QDialog>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;

namespace markerlabel {

// Asks which model to run on which frames, at which confidence; remembers the answers. The
// window runs the job (progress and cancel in its status bar).
class AssistDialog : public QDialog
{
    Q_OBJECT
public:
    explicit AssistDialog(QWidget *parent = nullptr);
    AssistRequest request() const;
    void setModel(const QString &path); // for tests and a model dropped on the window

private:
    void browse();
    void remember() const;
    void updateRunButton();

    QLineEdit *m_model;
    QComboBox *m_frames;
    QDoubleSpinBox *m_confidence;
    QCheckBox *m_verifiedOnly;
    QPushButton *m_run = nullptr;
};

} // namespace markerlabel
