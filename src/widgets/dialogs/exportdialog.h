#pragma once

#include "jobs/exportjob.h"
#include "jobs/foxgloveexportjob.h"

#include <QDialog>
#include <QFutureWatcher>
#include <QTimer>

#include <memory>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QHBoxLayout;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace markerlabel {

// Export options with a live preview of what would be written (images and labels per split
// and class, frames left out and why). The preview is planned on a worker from a read-only view
// of the project; writing is an ExportJob, which remembers the splits in the project afterwards.
// The format Foxglove writes the labels back into each ROS bag's recording instead (an MCAP file
// per bag, FoxgloveExportJob), previewed as the bags and frames it would write.
class ExportDialog : public QDialog
{
    Q_OBJECT
public:
    ExportDialog(ProjectStore *store, QWidget *parent = nullptr);
    ~ExportDialog() override;

    ExportOptions options() const;
    bool foxgloveChosen() const;
    void setOutputDir(const QString &dir);
    void startExport();
    const ExportPlan &previewPlan() const { return m_preview; }
    QString resultText() const;
    QString summaryText() const;
    // The CLI's messages in the dialog's words: its flags named as the controls that set them.
    static QString inDialogWords(QString text);

signals:
    void previewUpdated();
    void exportFinished(bool ok);

private:
    QFormLayout *buildOptions();
    void buildPreview();
    QHBoxLayout *buildButtons();
    void connectPreview();
    void schedulePreview();
    void runPreview();
    void showPreview();
    void onExportDone();
    void writeExport();
    bool isExporting() const;
    QStringList emptySplits(const ExportPlan &plan) const;
    void showFoxglovePreview();
    void writeFoxglove();
    void onFoxgloveDone();

    ProjectStore *m_store;
    QLineEdit *m_out;
    QComboBox *m_format, *m_splitMode, *m_include, *m_link;
    QLineEdit *m_splitValues;
    QSpinBox *m_seed, *m_augment, *m_blur;
    QDoubleSpinBox *m_negatives;
    QCheckBox *m_flagged, *m_force, *m_resplit, *m_withImages;
    QList<QWidget *> m_yoloOnly; // controls that mean nothing to the Foxglove export
    QTableWidget *m_table;
    QLabel *m_previewTitle;
    QFormLayout *m_form;
    QLabel *m_summary, *m_result;
    QProgressBar *m_progress;
    QPushButton *m_export, *m_cancel, *m_openFolder;
    QTimer m_previewTimer;
    QFutureWatcher<ExportPlan> m_previewWatcher;
    bool m_previewAgain = false;
    ExportPlan m_preview;
    QString m_writtenTo; // the folder of the last successful export, until an option changes
    std::unique_ptr<ExportJob> m_job;
    QFutureWatcher<FoxgloveExporter::Preview> m_foxglovePreviewWatcher;
    std::unique_ptr<FoxgloveExportJob> m_foxgloveJob;
};

} // namespace markerlabel
