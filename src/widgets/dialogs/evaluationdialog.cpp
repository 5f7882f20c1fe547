#include "dialogs/evaluationdialog.h"

#include "charts/sweepchart.h"

#include <QApplication>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

namespace markerlabel {

EvaluationDialog::EvaluationDialog(ProjectStore *store, QWidget *parent)
    : QDialog(parent)
    , m_store(store)
    , m_source(new QLineEdit(this))
    , m_thresholds(new QLineEdit(QStringLiteral("0.3:0.8:0.1"), this))
    , m_ceiling(new QLineEdit(this))
    , m_frames(new QComboBox(this))
    , m_progress(new QProgressBar(this))
    , m_run(new QPushButton(tr("Run sweep"), this))
    , m_cancel(new QPushButton(tr("Cancel"), this))
    , m_status(new QLabel(this))
    , m_chart(new SweepChart(this))
{
    setWindowTitle(tr("Evaluate a Model"));
    setObjectName(QStringLiteral("evaluationDialog"));
    m_source->setPlaceholderText(tr("model.onnx, or a folder of yolo predict save_txt files"));
    m_ceiling->setPlaceholderText(tr("optional, e.g. 0.05"));
    m_frames->setObjectName(QStringLiteral("groundTruth"));
    m_frames->addItem(tr("Reviewed frames of the test split"), int(SweepFrames::Test));
    m_frames->addItem(tr("All reviewed frames"), int(SweepFrames::Reviewed));
    m_frames->addItem(tr("The test split of an export folder"), int(SweepFrames::Export));
    // The export folder, asked for only when that ground truth is chosen.
    m_exportDir = new QLineEdit(this);
    m_exportDir->setObjectName(QStringLiteral("groundTruthExport"));
    m_exportDir->setPlaceholderText(tr("a dataset folder MarkerLabel exported"));
    auto *exportBrowse = new QPushButton(tr("Folder…"), this);
    connect(exportBrowse, &QPushButton::clicked, this, [this] {
        const QString d =
            QFileDialog::getExistingDirectory(this, tr("Exported Dataset"), m_exportDir->text());
        if (!d.isEmpty())
            m_exportDir->setText(d);
    });
    m_exportRow = new QWidget(this);
    auto *exportLayout = new QHBoxLayout(m_exportRow);
    exportLayout->setContentsMargins(0, 0, 0, 0);
    exportLayout->addWidget(m_exportDir, 1);
    exportLayout->addWidget(exportBrowse);
    m_exportRow->setVisible(false);
    connect(m_frames, &QComboBox::currentIndexChanged, this, [this] {
        m_exportRow->setVisible(SweepFrames(m_frames->currentData().toInt()) ==
                                SweepFrames::Export);
    });
    m_warning = new QLabel(this);
    m_warning->setObjectName(QStringLiteral("sweepWarning"));
    m_warning->setWordWrap(true);
    m_warning->hide();
    auto *model = new QPushButton(tr("Model…"), this);
    auto *folder = new QPushButton(tr("Predictions…"), this);
    connect(model, &QPushButton::clicked, this, [this] {
        const QString f =
            QFileDialog::getOpenFileName(this, tr("ONNX Model"), QString(), tr("ONNX (*.onnx)"));
        if (!f.isEmpty())
            m_source->setText(f);
    });
    connect(folder, &QPushButton::clicked, this, [this] {
        const QString d = QFileDialog::getExistingDirectory(this, tr("Predictions Folder"));
        if (!d.isEmpty())
            m_source->setText(d);
    });
    auto *sourceRow = new QHBoxLayout;
    sourceRow->addWidget(m_source, 1);
    sourceRow->addWidget(model);
    sourceRow->addWidget(folder);
    auto *form = new QFormLayout;
    form->addRow(tr("Detections"), sourceRow);
    form->addRow(tr("Ground truth"), m_frames);
    form->addRow(QString(), m_exportRow);
    form->addRow(tr("Thresholds"), m_thresholds);
    form->addRow(tr("Misidentification ceiling"), m_ceiling);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_status, 1);
    buttons->addWidget(m_progress);
    buttons->addWidget(m_run);
    buttons->addWidget(m_cancel);
    m_progress->hide();
    auto *layout = new QVBoxLayout(this);
    layout->addLayout(form);
    layout->addLayout(buttons);
    layout->addWidget(m_warning);
    layout->addWidget(m_chart, 1);
    connect(m_run, &QPushButton::clicked, this, &EvaluationDialog::runSweep);
    connect(m_cancel, &QPushButton::clicked, this, [this] {
        if (isRunning())
            m_job->cancel();
        else
            reject();
    });
    connect(m_chart, &SweepChart::frameActivated, this, &EvaluationDialog::frameActivated);
    resize(1100, 800);
}

void EvaluationDialog::setSource(const QString &modelOrPredictions)
{
    m_source->setText(modelOrPredictions);
}

QString EvaluationDialog::statusText() const
{
    return m_status->text();
}

bool EvaluationDialog::isRunning() const
{
    return m_job && m_job->isRunning();
}

bool EvaluationDialog::runSweep()
{
    if (isRunning())
        return false;
    SweepRequest request;
    const QString source = m_source->text().trimmed();
    if (QFileInfo(source).isDir())
        request.predictionsDir = source;
    else
        request.model = source;
    request.frames = SweepFrames(m_frames->currentData().toInt());
    QString error;
    if (request.frames == SweepFrames::Export) {
        request.exportDir = m_exportDir->text().trimmed();
        if (request.exportDir.isEmpty()) {
            m_status->setText(
                tr("Choose the exported dataset whose test split is the ground truth."));
            return false;
        }
    }
    const std::optional<QList<double>> thresholds =
        Sweep::parseThresholds(m_thresholds->text(), &error);
    if (source.isEmpty() || !thresholds) {
        m_status->setText(source.isEmpty() ? tr("Choose a model or a predictions folder.") : error);
        return false;
    }
    request.options.thresholds = *thresholds;
    if (!m_ceiling->text().trimmed().isEmpty())
        request.options.maxMisidentification = m_ceiling->text().toDouble();
    m_run->setEnabled(false);
    m_progress->setRange(0, 0);
    m_progress->show();
    m_status->setText(tr("Preparing…"));
    m_job = std::make_unique<SweepJob>(m_store, request);
    connect(m_job.get(), &Job::progress, this, [this](int done, int total) {
        m_progress->setRange(0, total);
        m_progress->setValue(done);
        m_status->setText(tr("%1 %2/%3").arg(m_job->title()).arg(done).arg(total));
    });
    connect(m_job.get(), &Job::finished, this, &EvaluationDialog::onSweepFinished);
    m_job->start(); // fails at once when the request cannot run (no frames, no model)
    return isRunning() || !m_job->hasFailed();
}

void EvaluationDialog::onSweepFinished()
{
    m_run->setEnabled(true);
    m_progress->hide();
    if (m_job->hasFailed()) {
        // The job speaks to the CLI too; here its flag is the ground-truth choice above.
        QString error = m_job->errorString();
        error.replace(QLatin1String("use --frames reviewed"),
                      tr("choose “All reviewed frames” as ground truth"));
        m_status->setText(tr("<span style='color:#c0392b'>%1</span>").arg(error.toHtmlEscaped()));
        emit sweepFinished(false);
        return;
    }
    const SweepResult &result = m_job->result();
    const QStringList &problems = m_job->problems();
    m_chart->setResult(result);
    const QString warning = result.truthWarning();
    m_warning->setText(tr("<span style='color:#b35900'><b>Ground truth:</b> %1.</span>")
                           .arg(warning.toHtmlEscaped()));
    m_warning->setVisible(!warning.isEmpty());
    m_status->setText(problems.isEmpty() ? tr("Done: %1 frames.").arg(result.frames)
                                         : tr("Done, %1 lines skipped: %2")
                                               .arg(problems.size())
                                               .arg(problems.first().toHtmlEscaped()));
    emit sweepFinished(true);
}

} // namespace markerlabel
