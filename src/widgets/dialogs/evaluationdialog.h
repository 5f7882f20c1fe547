#pragma once

#include "evaluation/sweeprunner.h"

#include <QDialog>

class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace markerlabel {

class SweepChart;

// Runs a threshold sweep from the GUI (an ONNX model or a predictions folder) and shows it.
// Inference runs on a worker thread and is cached in the project; the first run of a model
// shows progress and can be cancelled while the window stays responsive.
class EvaluationDialog : public QDialog
{
    Q_OBJECT
public:
    EvaluationDialog(ProjectStore *store, QWidget *parent = nullptr);
    void setSource(const QString &modelOrPredictions);
    void setGroundTruthExport(const QString &exportDir); // the test split of that export
    bool runSweep(); // false with the reason shown
    SweepChart *chart() const { return m_chart; }
    QString statusText() const;

signals:
    void frameActivated(const QString &displayName);

private:
    ProjectStore *m_store;
    QLineEdit *m_source, *m_thresholds, *m_ceiling, *m_exportDir;
    QWidget *m_exportRow;
    QLabel *m_warning;
    QComboBox *m_frames;
    QProgressBar *m_progress;
    QPushButton *m_run, *m_cancel;
    QLabel *m_status;
    SweepChart *m_chart;
    bool m_running = false;
    bool m_cancelled = false;
};

} // namespace markerlabel
