#pragma once

#include "jobs/sweepjob.h"

#include <QDialog>

#include <memory>

class QComboBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;

namespace markerlabel {

class SweepChart;

// Runs a threshold sweep from the GUI (an ONNX model or a predictions folder) and shows it.
// The sweep is a SweepJob: inference on a worker, cached in the project; the dialog shows its
// progress, Cancel stops it, and the window stays responsive throughout.
class EvaluationDialog : public QDialog
{
    Q_OBJECT
public:
    EvaluationDialog(ProjectStore *store, QWidget *parent = nullptr);
    void setSource(const QString &modelOrPredictions);
    // Starts a sweep; false (with the reason shown) when it cannot start or fails at once.
    // sweepFinished() follows when it ran.
    bool runSweep();
    bool isRunning() const;
    SweepChart *chart() const { return m_chart; }
    QString statusText() const;

signals:
    void frameActivated(const QString &displayName);
    void sweepFinished(bool ok);

private:
    void onSweepFinished();

    ProjectStore *m_store;
    QLineEdit *m_source, *m_thresholds, *m_ceiling, *m_exportDir;
    QWidget *m_exportRow;
    QLabel *m_warning;
    QComboBox *m_frames;
    QProgressBar *m_progress;
    QPushButton *m_run, *m_cancel;
    QLabel *m_status;
    SweepChart *m_chart;
    std::unique_ptr<SweepJob> m_job;
};

} // namespace markerlabel
