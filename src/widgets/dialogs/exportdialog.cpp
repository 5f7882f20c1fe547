#include "dialogs/exportdialog.h"

#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDesktopServices>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QUrl>
#include <QtConcurrent/QtConcurrentRun>

namespace markerlabel {

ExportDialog::ExportDialog(ProjectStore *store, QWidget *parent)
    : QDialog(parent)
    , m_store(store)
{
    setWindowTitle(tr("Export YOLO Dataset"));
    setObjectName(QStringLiteral("exportDialog"));
    QFormLayout *form = buildOptions();
    buildPreview();
    QHBoxLayout *buttons = buildButtons();
    auto *preview = new QVBoxLayout;
    m_previewTitle = new QLabel(tr("<b>Preview</b>: labels per class and split"), this);
    preview->addWidget(m_previewTitle);
    preview->addWidget(m_table, 1);
    preview->addWidget(m_summary);
    preview->addStretch(); // holds the summary up under its title where there is no table
    auto *columns = new QHBoxLayout;
    columns->addLayout(form);
    columns->addLayout(preview, 1);
    auto *layout = new QVBoxLayout(this);
    layout->addLayout(columns, 1);
    layout->addWidget(m_result);
    layout->addLayout(buttons);
    resize(980, 640);

    connectPreview();
}

// The export's options, each a control with the CLI option's meaning.
QFormLayout *ExportDialog::buildOptions()
{
    m_out = new QLineEdit(this);
    m_out->setObjectName(QStringLiteral("exportOut"));
    m_out->setText(QFileInfo(m_store->filePath()).absolutePath() + QStringLiteral("/dataset"));
    auto *browse = new QPushButton(tr("Browse…"), this);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString dir =
            QFileDialog::getExistingDirectory(this, tr("Dataset Folder"), m_out->text());
        if (!dir.isEmpty())
            m_out->setText(dir);
    });
    auto *outRow = new QHBoxLayout;
    outRow->addWidget(m_out, 1);
    outRow->addWidget(browse);

    m_format = new QComboBox(this);
    m_format->setObjectName(QStringLiteral("exportFormat"));
    m_format->addItem(tr("detect: boxes"), int(YoloFormat::Detect));
    m_format->addItem(tr("obb: the 4 marker corners"), int(YoloFormat::Obb));
    m_format->addItem(tr("pose: box + 4 corner keypoints"), int(YoloFormat::Pose));
    m_format->addItem(tr("Foxglove: the labels back into each ROS bag's recording"), -1);
    m_withImages = new QCheckBox(tr("Also the frames, so the file stands alone"), this);
    m_withImages->setObjectName(QStringLiteral("exportWithImages"));
    m_withImages->setToolTip(tr("Without them, open each file together with its recording in "
                                "Foxglove"));
    m_splitMode = new QComboBox(this);
    m_splitMode->addItem(tr("Ratios train,val,test"));
    m_splitMode->addItem(tr("Labels per class train,val,test"));
    m_splitMode->addItem(tr("Paper: 130 / 25 / 200 per marker"));
    m_splitValues = new QLineEdit(QStringLiteral("0.7,0.15,0.15"), this);
    m_splitValues->setObjectName(QStringLiteral("exportSplitValues"));
    m_seed = new QSpinBox(this);
    m_seed->setRange(0, 1'000'000);
    m_include = new QComboBox(this);
    m_include->setObjectName(QStringLiteral("exportInclude"));
    m_include->addItem(tr("Accepted and manual labels"), int(IncludeMode::Accepted));
    m_include->addItem(tr("Only frames a person reviewed"), int(IncludeMode::Reviewed));
    m_include->addItem(tr("Also unreviewed automatic labels"), int(IncludeMode::All));
    m_flagged = new QCheckBox(tr("Include frames still flagged needs_review"), this);
    m_negatives = new QDoubleSpinBox(this);
    m_negatives->setRange(0, 1);
    m_negatives->setSingleStep(0.05);
    m_negatives->setValue(0.1);
    m_augment = new QSpinBox(this);
    m_augment->setRange(0, 20);
    m_blur = new QSpinBox(this);
    m_blur->setRange(0, 20);
    m_link = new QComboBox(this);
    m_link->addItem(tr("Copy images"), int(LinkMode::Copy));
    m_link->addItem(tr("Hard-link images"), int(LinkMode::Hardlink));
    m_link->addItem(tr("Symlink images"), int(LinkMode::Symlink));
    m_resplit = new QCheckBox(tr("Split anew (ignore the splits of earlier exports)"), this);
    m_resplit->setObjectName(QStringLiteral("exportResplit"));
    m_force =
        new QCheckBox(tr("Write into a non-empty folder that is not an earlier export"), this);
    m_force->setObjectName(QStringLiteral("exportForce"));

    auto *form = new QFormLayout;
    form->addRow(tr("Folder"), outRow);
    form->addRow(tr("Format"), m_format);
    form->addRow(QString(), m_withImages);
    form->addRow(tr("Split"), m_splitMode);
    form->addRow(QString(), m_splitValues);
    form->addRow(tr("Seed"), m_seed);
    form->addRow(tr("Labels"), m_include);
    form->addRow(QString(), m_flagged);
    form->addRow(tr("Background share"), m_negatives);
    form->addRow(tr("Augmented variants"), m_augment);
    form->addRow(tr("Blur-synthesised variants"), m_blur);
    form->addRow(tr("Images"), m_link);
    form->addRow(QString(), m_resplit);
    form->addRow(QString(), m_force);
    m_yoloOnly = {m_splitMode, m_splitValues, m_seed, m_include, m_flagged, m_negatives,
                  m_augment,   m_blur,        m_link, m_resplit, m_force};
    m_form = form;
    return form;
}

void ExportDialog::buildPreview()
{
    m_table = new QTableWidget(0, 3, this);
    m_table->setObjectName(QStringLiteral("exportPreview"));
    m_table->setHorizontalHeaderLabels({tr("train"), tr("val"), tr("test")});
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_summary = new QLabel(this);
    m_summary->setObjectName(QStringLiteral("exportSummary"));
    m_summary->setWordWrap(true);
    m_result = new QLabel(this);
    m_result->setObjectName(QStringLiteral("exportResult"));
    m_result->setWordWrap(true);
    m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
}

QHBoxLayout *ExportDialog::buildButtons()
{
    m_progress = new QProgressBar(this);
    m_progress->hide();
    m_export = new QPushButton(tr("Export"), this);
    m_export->setObjectName(QStringLiteral("exportButton"));
    m_export->setDefault(true);
    m_cancel = new QPushButton(tr("Cancel"), this);
    m_cancel->setObjectName(QStringLiteral("cancelButton"));
    m_openFolder = new QPushButton(tr("Open folder"), this);
    m_openFolder->setObjectName(QStringLiteral("openFolderButton"));
    m_openFolder->hide();
    connect(m_export, &QPushButton::clicked, this, &ExportDialog::startExport);
    connect(m_cancel, &QPushButton::clicked, this, [this] {
        if (isExporting() && m_job)
            m_job->cancel();
        else if (isExporting())
            m_foxgloveJob->cancel();
        else if (!m_writtenTo.isEmpty())
            accept();
        else
            reject();
    });
    connect(m_openFolder, &QPushButton::clicked, this,
            [this] { QDesktopServices::openUrl(QUrl::fromLocalFile(m_writtenTo)); });
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_progress, 1);
    buttons->addStretch();
    buttons->addWidget(m_openFolder);
    buttons->addWidget(m_export);
    buttons->addWidget(m_cancel);
    return buttons;
}

// A change of any option plans the export again, a moment later, on a worker.
void ExportDialog::connectPreview()
{
    m_previewTimer.setSingleShot(true);
    m_previewTimer.setInterval(250);
    connect(&m_previewTimer, &QTimer::timeout, this, &ExportDialog::runPreview);
    connect(&m_previewWatcher, &QFutureWatcher<ExportPlan>::finished, this, [this] {
        m_preview = m_previewWatcher.result();
        showPreview();
        if (std::exchange(m_previewAgain, false))
            runPreview();
    });
    connect(&m_foxglovePreviewWatcher, &QFutureWatcher<FoxgloveExporter::Preview>::finished, this,
            &ExportDialog::showFoxglovePreview);
    // The Foxglove format takes its own few options; the dataset's mean nothing to it.
    auto showFormat = [this] {
        const bool foxglove = foxgloveChosen();
        for (QWidget *w : std::as_const(m_yoloOnly))
            m_form->setRowVisible(w, !foxglove);
        m_form->setRowVisible(m_withImages, foxglove);
        m_table->setVisible(!foxglove);
        m_previewTitle->setText(foxglove ? tr("<b>Preview</b>: what goes back into the recordings")
                                         : tr("<b>Preview</b>: labels per class and split"));
        setWindowTitle(foxglove ? tr("Export Labels to Foxglove") : tr("Export YOLO Dataset"));
    };
    connect(m_format, &QComboBox::currentIndexChanged, this, showFormat);
    showFormat();
    connect(m_splitMode, &QComboBox::currentIndexChanged, this, [this](int mode) {
        m_splitValues->setEnabled(mode != 2);
        m_splitValues->setText(mode == 0 ? QStringLiteral("0.7,0.15,0.15")
                                         : QStringLiteral("130,25,200"));
    });
    for (QComboBox *c : {m_format, m_splitMode, m_include, m_link})
        connect(c, &QComboBox::currentIndexChanged, this, &ExportDialog::schedulePreview);
    for (QSpinBox *b : {m_seed, m_augment, m_blur})
        connect(b, &QSpinBox::valueChanged, this, &ExportDialog::schedulePreview);
    connect(m_negatives, &QDoubleSpinBox::valueChanged, this, &ExportDialog::schedulePreview);
    for (QCheckBox *c : {m_flagged, m_resplit, m_withImages})
        connect(c, &QCheckBox::toggled, this, &ExportDialog::schedulePreview);
    connect(m_splitValues, &QLineEdit::textChanged, this, &ExportDialog::schedulePreview);
    runPreview();
}

ExportDialog::~ExportDialog()
{
    m_job.reset(); // cancels a running export and waits for its worker
    m_foxgloveJob.reset();
    m_previewWatcher.waitForFinished();
    m_foxglovePreviewWatcher.waitForFinished();
}

void ExportDialog::setOutputDir(const QString &dir)
{
    m_out->setText(dir);
}

bool ExportDialog::foxgloveChosen() const
{
    return m_format->currentData().toInt() < 0;
}

ExportOptions ExportDialog::options() const
{
    ExportOptions o;
    o.outDir = m_out->text();
    o.format = foxgloveChosen() ? YoloFormat::Detect : YoloFormat(m_format->currentData().toInt());
    o.split.seed = quint64(m_seed->value());
    const QStringList parts = m_splitValues->text().split(u',');
    if (m_splitMode->currentIndex() == 2) {
        o.split.perClass = SplitOptions::paperCounts();
    } else if (parts.size() == 3) {
        const double a = parts[0].toDouble(), b = parts[1].toDouble(), c = parts[2].toDouble();
        if (m_splitMode->currentIndex() == 1 && b > 0)
            o.split.perClass = std::array<int, kSplitCount>{int(a), int(b), int(c)};
        else if (a + b + c > 0 && b > 0)
            o.split.ratios = {a / (a + b + c), b / (a + b + c), c / (a + b + c)};
    }
    o.include = IncludeMode(m_include->currentData().toInt());
    o.includeFlagged = m_flagged->isChecked();
    o.negatives = m_negatives->value();
    o.augment = m_augment->value();
    o.blurSynthesis = m_blur->value();
    o.link = LinkMode(m_link->currentData().toInt());
    o.resplit = m_resplit->isChecked();
    o.force = m_force->isChecked();
    return o;
}

void ExportDialog::schedulePreview()
{
    // Changed options make a new export: Export is offered again, Close becomes Cancel.
    if (!m_writtenTo.isEmpty() && !isExporting()) {
        m_writtenTo.clear();
        m_openFolder->hide();
        m_export->show();
        m_export->setDefault(true); // Enter exports again, not closes
        m_cancel->setText(tr("Cancel"));
    }
    m_export->setEnabled(
        false); // until the preview (and its empty-split check) matches the options
    m_previewTimer.start();
}

QString ExportDialog::inDialogWords(QString text)
{
    static const std::pair<const char *, const char *> words[] = {
        {"use --force", QT_TRANSLATE_NOOP("ExportDialog", "tick “Write into a non-empty folder”")},
        {"even with --force",
         QT_TRANSLATE_NOOP("ExportDialog", "even when writing into a non-empty folder")},
        {"(see --include all)",
         QT_TRANSLATE_NOOP("ExportDialog", "(“Also unreviewed automatic labels” adds them)")},
        {"(--include reviewed)",
         QT_TRANSLATE_NOOP("ExportDialog", "(“Only frames a person reviewed”)")},
        {"the --negatives share", QT_TRANSLATE_NOOP("ExportDialog", "the background share")},
    };
    for (const auto &[cli, dialog] : words)
        text.replace(QLatin1String(cli), QCoreApplication::translate("ExportDialog", dialog));
    return text;
}

QStringList ExportDialog::emptySplits(const ExportPlan &plan) const
{
    QStringList empty;
    if (plan.items.isEmpty())
        return empty;
    for (Split s : {Split::Train, Split::Val, Split::Test})
        if (plan.split.images[int(s)] == 0)
            empty << keyword(s);
    return empty;
}

void ExportDialog::runPreview()
{
    if (foxgloveChosen()) {
        if (!m_foxglovePreviewWatcher.isRunning())
            m_foxglovePreviewWatcher.setFuture(
                QtConcurrent::run(&FoxgloveExporter::previewOf, m_store->filePath()));
        return;
    }
    if (m_previewWatcher.isRunning()) {
        m_previewAgain = true;
        return;
    }
    m_previewWatcher.setFuture(
        QtConcurrent::run(&ExportJob::planOf, m_store->filePath(), options()));
}

void ExportDialog::showPreview()
{
    if (foxgloveChosen()) // a dataset's preview that came in after the format changed
        return;
    const ExportPlan &plan = m_preview;
    QStringList rows;
    QList<std::array<int, kSplitCount>> values;
    for (const MarkerClass &c : plan.markers.classes()) {
        std::array<int, kSplitCount> v{};
        int sum = 0;
        for (int s = 0; s < kSplitCount; ++s)
            sum += v[s] = plan.split.labelsPerClass[s].value(c.classIndex);
        if (sum > 0) {
            rows << (c.name == QString::number(c.markerId)
                         ? c.name
                         : QStringLiteral("%1 (%2)").arg(c.name).arg(c.markerId));
            values << v;
        }
    }
    rows << tr("images") << tr("backgrounds");
    values << plan.split.images << plan.split.backgrounds;
    m_table->setRowCount(int(rows.size()));
    m_table->setVerticalHeaderLabels(rows);
    for (int r = 0; r < rows.size(); ++r)
        for (int s = 0; s < kSplitCount; ++s)
            m_table->setItem(r, s, new QTableWidgetItem(QString::number(values[r][s])));
    QStringList lines{tr("<b>%1 images</b> with %2 labels would be written.")
                          .arg(plan.items.size())
                          .arg(plan.labels)};
    for (auto it = plan.leftOut.cbegin(); it != plan.leftOut.cend(); ++it)
        lines << tr("Left out: %1 frames, %2.")
                     .arg(it.value())
                     .arg(inDialogWords(it.key()).toHtmlEscaped());
    if (const QStringList empty = emptySplits(plan); !empty.isEmpty())
        lines << tr("<span style='color:#b35900'>No image goes to %1: training needs train and val "
                    "images, and an "
                    "evaluation on the test split has nothing to use. Change the split or review "
                    "more frames.</span>")
                     .arg(empty.join(tr(" and ")));
    m_summary->setText(lines.join(QStringLiteral("<br>")));
    m_export->setEnabled(!plan.items.isEmpty() && !isExporting());
    emit previewUpdated();
}

void ExportDialog::startExport()
{
    if (isExporting())
        return;
    if (foxgloveChosen())
        return writeFoxglove();
    const QStringList empty = emptySplits(m_preview);
    if (empty.isEmpty())
        return writeExport();
    // Asked before anything is written: an empty split is a dataset that cannot be trained on
    // or evaluated, and is easy to miss in the table.
    auto *ask =
        new QMessageBox(QMessageBox::Warning, tr("Empty split"),
                        tr("No image goes to %1. Export anyway?").arg(empty.join(tr(" and "))),
                        QMessageBox::NoButton, this);
    ask->setObjectName(QStringLiteral("emptySplitWarning"));
    ask->setAttribute(Qt::WA_DeleteOnClose);
    QPushButton *anyway = ask->addButton(tr("Export anyway"), QMessageBox::AcceptRole);
    anyway->setObjectName(QStringLiteral("exportAnywayButton"));
    ask->setDefaultButton(ask->addButton(QMessageBox::Cancel));
    connect(anyway, &QPushButton::clicked, this, &ExportDialog::writeExport);
    ask->open();
}

void ExportDialog::writeExport()
{
    if (isExporting())
        return;
    m_progress->setValue(0);
    m_progress->show();
    m_export->setEnabled(false);
    m_result->setText(tr("Exporting…"));
    m_job = std::make_unique<ExportJob>(m_store, options());
    connect(m_job.get(), &Job::progress, this, [this](int done, int total) {
        m_progress->setRange(0, total);
        m_progress->setValue(done);
    });
    connect(m_job.get(), &Job::finished, this, &ExportDialog::onExportDone);
    m_job->start();
}

bool ExportDialog::isExporting() const
{
    return (m_job && m_job->isRunning()) || (m_foxgloveJob && m_foxgloveJob->isRunning());
}

void ExportDialog::showFoxglovePreview()
{
    if (!foxgloveChosen())
        return;
    const FoxgloveExporter::Preview p = m_foxglovePreviewWatcher.result();
    QStringList lines{tr("<b>%1 labelled frames</b> of %2 ROS bags, with %3 labels, would be "
                         "written: an MCAP file per bag, a foxglove.ImageAnnotations message per "
                         "frame on <i>image topic</i>/annotations.")
                          .arg(p.frames)
                          .arg(p.bags)
                          .arg(p.labels)};
    if (p.notFromBags > 0)
        lines << tr("Left out: %1 labelled frames of folders and videos (no recording to go back "
                    "to).")
                     .arg(p.notFromBags);
    m_summary->setText(lines.join(QStringLiteral("<br>")));
    m_export->setEnabled(p.frames > 0 && !isExporting());
    emit previewUpdated();
}

void ExportDialog::writeFoxglove()
{
    m_progress->setValue(0);
    m_progress->show();
    m_export->setEnabled(false);
    m_result->setText(tr("Exporting…"));
    m_foxgloveJob = std::make_unique<FoxgloveExportJob>(
        m_store, FoxgloveOptions{m_out->text(), m_withImages->isChecked()});
    connect(m_foxgloveJob.get(), &Job::progress, this, [this](int done, int total) {
        m_progress->setRange(0, total);
        m_progress->setValue(done);
    });
    connect(m_foxgloveJob.get(), &Job::finished, this, &ExportDialog::onFoxgloveDone);
    m_foxgloveJob->start();
}

void ExportDialog::onFoxgloveDone()
{
    m_progress->hide();
    const FoxgloveSummary &s = m_foxgloveJob->summary();
    const QString folder = QDir(m_out->text()).absolutePath();
    const bool ok = !m_foxgloveJob->hasFailed() && !m_foxgloveJob->isCancelled();
    QStringList lines;
    if (ok)
        lines << tr("<b>Written:</b> %n file(s) for %1 bags, %2 annotation messages with %3 "
                    "labels, to <b>%4</b>. Open each with its recording in Foxglove and choose "
                    "the <i>…/annotations</i> topic in the Image panel.",
                    nullptr, int(s.files.size()))
                     .arg(s.bags)
                     .arg(s.messages)
                     .arg(s.labels)
                     .arg(folder.toHtmlEscaped());
    else
        lines << tr("<span style='color:#c0392b'>Export failed: %1</span>")
                     .arg(m_foxgloveJob->errorString().toHtmlEscaped());
    if (!s.problems.isEmpty())
        lines << tr("Left out: %1")
                     .arg(s.problems.mid(0, 5).join(QStringLiteral("; ")).toHtmlEscaped());
    m_result->setText(lines.join(QStringLiteral("<br>")));
    if (ok) {
        m_writtenTo = folder;
        m_export->hide();
        m_openFolder->show();
        m_cancel->setText(tr("Close"));
        m_cancel->setDefault(true);
    }
    m_export->setEnabled(true);
    emit exportFinished(ok);
}

void ExportDialog::onExportDone()
{
    const ExportOutcome &outcome = m_job->outcome();
    m_progress->hide();
    const ExportSummary &s = outcome.summary;
    const QString folder =
        QDir(outcome.plan.items.isEmpty() ? m_out->text() : options().outDir).absolutePath();
    QStringList lines;
    if (outcome.written) {
        const auto &images = outcome.plan.split.images;
        lines << tr("<b>Written:</b> %1 images (train %2, val %3, test %4) with %5 labels to "
                    "<b>%6</b>.")
                     .arg(s.images)
                     .arg(images[0])
                     .arg(images[1])
                     .arg(images[2])
                     .arg(s.labels)
                     .arg(folder.toHtmlEscaped());
        if (s.augmented + s.blurred > 0)
            lines << tr("Also %1 augmented and %2 blur-synthesised training images.")
                         .arg(s.augmented)
                         .arg(s.blurred);
        lines << tr("Train with: <code>yolo %1 train data=%2/data.yaml fliplr=0</code>")
                     .arg(keyword(options().format), folder.toHtmlEscaped());
    } else if (s.cancelled) {
        lines << tr("Export cancelled; %1 images were written to %2 and are listed there, so the "
                    "next export "
                    "replaces them.")
                     .arg(s.images)
                     .arg(folder.toHtmlEscaped());
    } else {
        lines << tr("<span style='color:#c0392b'>Export failed: %1</span>")
                     .arg(inDialogWords(m_job->errorString()).toHtmlEscaped());
    }
    auto list = [&](const QString &title, const QStringList &items) {
        if (!items.isEmpty())
            lines << tr("%1: %2").arg(title,
                                      items.mid(0, 5).join(QStringLiteral("; ")).toHtmlEscaped()) +
                         (items.size() > 5 ? tr(" and %1 more").arg(items.size() - 5) : QString());
    };
    list(tr("Left out while writing"), s.skipped);
    list(tr("Written under another name"), s.renamed);
    list(tr("Kept (changed since the earlier export)"), s.kept);
    list(tr("Not written by this export"), s.foreign);
    m_result->setText(lines.join(QStringLiteral("<br>")));
    if (outcome.written) {
        m_writtenTo = folder;
        m_summary->setText(
            tr("<b>%1 images</b> with %2 labels were written.").arg(s.images).arg(s.labels));
        m_export->hide();
        m_openFolder->show();
        m_cancel->setText(tr("Close"));
        m_cancel->setDefault(true);
    }
    m_export->setEnabled(true);
    emit exportFinished(outcome.written);
}

QString ExportDialog::resultText() const
{
    return m_result->text();
}

QString ExportDialog::summaryText() const
{
    return m_summary->text();
}

} // namespace markerlabel
