#include "mainwindow.h"

#include "appsettings.h"
#include "canvas/framecanvas.h"
#include "canvas/legendwidget.h"
#include "dialogs/settingsdialog.h"
#include "helpoverlay.h"
#include "jobs/annotatepipeline.h"
#include "jobs/assistjob.h"
#include "labelpanel.h"
#include "review/flagwords.h"
#include "review/reviewsession.h"
#include "shortcuts.h"
#include "startpage.h"
#include "ui_mainwindow.h"

#include <QCloseEvent>
#include <QDateTime>
#include <QDockWidget>
#include <QLabel>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QTableWidget>
#include <QtConcurrent/QtConcurrentRun>

#include <utility>

namespace markerlabel {

namespace {
struct FilterEntry {
    FrameFilter filter;
    const char *text;
};
const FilterEntry filterEntries[] = {
    {FrameFilter::All, QT_TRANSLATE_NOOP("MainWindow", "All frames")},
    {FrameFilter::NeedsReview, QT_TRANSLATE_NOOP("MainWindow", "Needs review")},
    {FrameFilter::Unreviewed, QT_TRANSLATE_NOOP("MainWindow", "Unreviewed")},
    {FrameFilter::HasSuggestions, QT_TRANSLATE_NOOP("MainWindow", "Has suggestions")},
    {FrameFilter::Accepted, QT_TRANSLATE_NOOP("MainWindow", "Reviewed")}, // the report's word
    {FrameFilter::Manual, QT_TRANSLATE_NOOP("MainWindow", "Manual labels")},
    {FrameFilter::Negatives, QT_TRANSLATE_NOOP("MainWindow", "Negatives")},
    {FrameFilter::Excluded, QT_TRANSLATE_NOOP("MainWindow", "Excluded")},
    {FrameFilter::HardExamples, QT_TRANSLATE_NOOP("MainWindow", "Hard examples")},
    {FrameFilter::ModelSuggestions, QT_TRANSLATE_NOOP("MainWindow", "Model suggestions")},
};

} // namespace

DetectorConfig MainWindow::detectorConfigOf(const ProjectStore &store)
{
    DetectorConfig config = store.detectorConfig().value_or(AppSettings::detectorDefaults());
    config.markers = store.markerSetOrDefault();
    return config;
}

MainWindow::MainWindow(QWidget *parent)
    : QMainWindow(parent)
    , m_ui(std::make_unique<Ui::MainWindow>())
{
    m_ui->setupUi(this);
    buildCentralArea();
    buildDocks();
    buildStatusBar();
    buildFrameListControls();
    connectCanvas();
    connectMenus();
    buildActions();
    buildToolBar();
    applyShortcuts();
    m_help = new HelpOverlay(this);

    // Digits typed anywhere in the window go to the selected label's ID.
    m_ui->frameList->installEventFilter(this);
    m_labelPanel->table()->installEventFilter(this);
    m_canvas->installEventFilter(this);
    m_canvas->viewport()->installEventFilter(this);
    m_ui->filterCombo->installEventFilter(this);
    m_ui->sortCombo->installEventFilter(this);
    m_ui->filterCombo->view()->installEventFilter(this);
    m_ui->sortCombo->view()->installEventFilter(this);

    watchBackgroundWork();
    restoreLayout();
    updateStartPage();
}

// The canvas and the start page share the right-hand side; the frame list is on the left.
void MainWindow::buildCentralArea()
{
    setWindowIcon(QIcon(QStringLiteral(":/icons/markerlabel.svg")));
    m_canvas = new FrameCanvas(m_ui->canvasHost);
    m_canvas->setObjectName(QStringLiteral("frameCanvas"));
    m_ui->canvasLayout->addWidget(m_canvas, 1);
    m_start = new StartPage(m_ui->canvasHost);
    m_ui->canvasLayout->addWidget(m_start, 1);
    connect(m_start, &StartPage::openProjectClicked, this, &MainWindow::chooseProject);
    connect(m_start, &StartPage::openFolderClicked, this,
            [this] { chooseImport(ImportKind::Folder); });
    connect(m_start, &StartPage::openVideoClicked, this,
            [this] { chooseImport(ImportKind::Video); });
    connect(m_start, &StartPage::openBagClicked, this, [this] { chooseImport(ImportKind::Bag); });
    connect(m_start, &StartPage::recentChosen, this, [this](const QString &file) {
        QString error;
        if (!openProject(file, &error))
            QMessageBox::warning(this, tr("Cannot open project"), error);
    });
    m_ui->splitter->setStretchFactor(1, 1);
    m_ui->splitter->setSizes({280, 1000});
    m_ui->frameList->setModel(&m_frames);
    m_ui->frameList->setTextElideMode(Qt::ElideMiddle); // long video frame names keep their ends
}

// The frame's labels and the legend, beside the canvas; View toggles them, the layout is kept.
void MainWindow::buildDocks()
{
    m_labelPanel = new LabelPanel(this);
    auto *labelsDock = new QDockWidget(tr("Labels"), this);
    labelsDock->setObjectName(QStringLiteral("labelsDock"));
    labelsDock->setWidget(m_labelPanel);
    addDockWidget(Qt::RightDockWidgetArea, labelsDock);
    m_legend = new LegendWidget(this);
    auto *legendDock = new QDockWidget(tr("Legend"), this);
    legendDock->setObjectName(QStringLiteral("legendDock"));
    legendDock->setWidget(m_legend);
    addDockWidget(Qt::RightDockWidgetArea, legendDock);
    m_ui->menuView->addAction(labelsDock->toggleViewAction());
    m_ui->menuView->addAction(legendDock->toggleViewAction());
    m_ui->menuView->addSeparator();
    connect(m_labelPanel, &LabelPanel::labelSelected, this,
            [this](qint64 id) { m_canvas->selectLabel(id); });
    connect(m_canvas, &FrameCanvas::selectionChanged, m_labelPanel, &LabelPanel::selectLabel);
    connect(m_labelPanel, &LabelPanel::labelActivated, this, [this](qint64 id) {
        m_canvas->selectLabel(id);
        pickIdForSelected();
    });
}

void MainWindow::buildStatusBar()
{
    m_progress = new QProgressBar(this);
    m_progress->setObjectName(QStringLiteral("progress"));
    m_progress->setMaximumWidth(240);
    m_cancel = new QPushButton(tr("Cancel"), this);
    m_cancel->setObjectName(QStringLiteral("cancelButton"));
    m_hiddenLabel = new QLabel(tr("<b>Labels hidden</b> (H shows them)"), this);
    m_hiddenLabel->setObjectName(QStringLiteral("labelsHidden"));
    m_hiddenLabel->hide();
    m_reviewProgress = new QLabel(this);
    m_reviewProgress->setObjectName(QStringLiteral("reviewProgress"));
    m_zoomLabel = new QLabel(this);
    m_zoomLabel->setObjectName(QStringLiteral("zoomLabel"));
    m_zoomLabel->setToolTip(
        tr("Zoom: F fits the frame, Ctrl+1 shows it 1:1, the wheel zooms at the cursor"));
    statusBar()->addPermanentWidget(m_hiddenLabel);
    statusBar()->addPermanentWidget(m_reviewProgress);
    statusBar()->addPermanentWidget(m_zoomLabel);
    statusBar()->addPermanentWidget(m_progress);
    statusBar()->addPermanentWidget(m_cancel);
    clearBusy();
    connect(m_cancel, &QPushButton::clicked, this, &MainWindow::cancelBackgroundWork);
}

void MainWindow::buildFrameListControls()
{
    for (const FilterEntry &e : filterEntries)
        m_ui->filterCombo->addItem(QCoreApplication::translate("MainWindow", e.text),
                                   int(e.filter));
    m_ui->sortCombo->addItem(tr("Import order"), int(FrameSort::ImportOrder));
    m_ui->sortCombo->addItem(tr("Name"), int(FrameSort::Name));
    m_ui->sortCombo->addItem(tr("Sequence"), int(FrameSort::Sequence));
    m_ui->sortCombo->addItem(tr("Sharpness (blurriest first)"), int(FrameSort::Sharpness));
    connect(m_ui->filterCombo, &QComboBox::activated, this, [this](int index) {
        m_frames.setFilter(FrameFilter(m_ui->filterCombo->itemData(index).toInt()));
        showReviewProgress();
        if (m_frames.rowCount() > 0)
            m_ui->frameList->setCurrentIndex(m_frames.index(0));
        else
            showRow(-1);
    });
    connect(m_ui->sortCombo, &QComboBox::activated, this, [this](int index) {
        const qint64 keep = m_currentFrameId;
        m_frames.setFrameSort(FrameSort(m_ui->sortCombo->itemData(index).toInt()));
        goToFrame(keep);
    });
    connect(
        m_ui->frameList->selectionModel(), &QItemSelectionModel::currentChanged, this,
        [this](const QModelIndex &current) { showRow(current.isValid() ? current.row() : -1); });
}

// The canvas reports intents; the session turns them into edits.
void MainWindow::connectCanvas()
{
    connect(m_canvas, &FrameCanvas::zoomChanged, this, [this](double zoom) {
        m_zoomLabel->setText(m_currentFrameId ? tr("Zoom %1 %").arg(qRound(zoom * 100))
                                              : QString());
    });
    connect(m_canvas, &FrameCanvas::labelMoved, this, [this](qint64 id, const Corners &corners) {
        if (m_session)
            m_session->moveLabel(id, corners);
    });
    connect(m_canvas, &FrameCanvas::boxDrawn, this, &MainWindow::onBoxDrawn);
    connect(m_canvas, &FrameCanvas::quadDrawn, this,
            [this](const Corners &corners) { addDrawnLabel(corners, boundingBox(corners)); });
    connect(m_canvas, &FrameCanvas::drawingCancelled, this,
            [this] { showMessage(tr("Drawing cancelled.")); });
    connect(m_canvas, &FrameCanvas::labelActivated, this, &MainWindow::pickIdForSelected);
    connect(m_canvas, &FrameCanvas::selectionChanged, this, [this] { m_typedId.clear(); });
}

void MainWindow::connectMenus()
{
    connect(m_ui->actionOpen, &QAction::triggered, this, &MainWindow::chooseProject);
    connect(m_ui->actionImportFolder, &QAction::triggered, this,
            [this] { chooseImport(ImportKind::Folder); });
    connect(m_ui->actionImportVideo, &QAction::triggered, this,
            [this] { chooseImport(ImportKind::Video); });
    connect(m_ui->actionImportBag, &QAction::triggered, this,
            [this] { chooseImport(ImportKind::Bag); });
    connect(m_ui->actionAnnotate, &QAction::triggered, this, &MainWindow::annotatePending);
    connect(m_ui->actionExport, &QAction::triggered, this, &MainWindow::openExportDialog);
    connect(m_ui->actionEvaluate, &QAction::triggered, this, &MainWindow::openEvaluationDialog);
    connect(m_ui->actionAssist, &QAction::triggered, this, &MainWindow::openAssistDialog);
    connect(m_ui->actionSettings, &QAction::triggered, this, [this] {
        auto *dialog = new SettingsDialog(this);
        dialog->setAttribute(Qt::WA_DeleteOnClose);
        connect(dialog, &QDialog::accepted, this, &MainWindow::applyShortcuts);
        dialog->open();
    });
    connect(m_ui->actionQuit, &QAction::triggered, this, &QWidget::close);
    m_recentMenu = new QMenu(tr("Open &Recent"), this);
    m_ui->menuFile->insertMenu(m_ui->actionImportFolder, m_recentMenu);
    rebuildRecentMenu();
}

// The counts of the filters and the open project's integrity check run on workers.
void MainWindow::watchBackgroundWork()
{
    m_countsTimer.setSingleShot(true);
    m_countsTimer.setInterval(150);
    connect(&m_countsTimer, &QTimer::timeout, this, &MainWindow::updateFilterCountsLater);
    connect(&m_countsWatcher, &QFutureWatcher<QList<int>>::finished, this, [this] {
        showFilterCounts(m_countsWatcher.result());
        if (std::exchange(m_countsAgain, false))
            updateFilterCountsLater();
    });
    connect(&m_verifyWatcher, &QFutureWatcher<QString>::finished, this, [this] {
        const QString problem = m_verifyWatcher.result();
        if (problem.isEmpty() || !m_store.isOpen() || m_store.filePath() != m_verifying)
            return; // sound, or another project was opened meanwhile
        m_pipeline.reset();
        m_session.reset();
        m_frames.setStore(nullptr);
        m_images.clear();
        m_store.close();
        showRow(-1);
        setWindowTitle(QStringLiteral("MarkerLabel"));
        updateStartPage();
        showMessage(problem, true);
        emit projectDamaged(problem);
    });
}

void MainWindow::updateStartPage()
{
    const bool open = m_store.isOpen();
    m_start->setVisible(!open);
    m_canvas->setVisible(open);
    m_ui->frameInfo->setVisible(open);
    if (!open)
        m_start->setRecent(QSettings().value(QStringLiteral("recentProjects")).toStringList());
}

void MainWindow::restoreLayout()
{
    QSettings settings;
    settings.beginGroup(QStringLiteral("window"));
    if (const QByteArray geometry = settings.value(QStringLiteral("geometry")).toByteArray();
        !geometry.isEmpty())
        restoreGeometry(geometry);
    if (const QByteArray state = settings.value(QStringLiteral("state")).toByteArray();
        !state.isEmpty())
        restoreState(state);
}

void MainWindow::showEvent(QShowEvent *event)
{
    QMainWindow::showEvent(event);
    // The splitter's sizes only hold once the docks beside it have their restored widths.
    if (std::exchange(m_splitterRestored, true))
        return;
    if (const QByteArray splitter =
            QSettings().value(QStringLiteral("window/splitter")).toByteArray();
        !splitter.isEmpty())
        m_ui->splitter->restoreState(splitter);
}

void MainWindow::saveLayout() const
{
    QSettings settings;
    settings.beginGroup(QStringLiteral("window"));
    settings.setValue(QStringLiteral("geometry"), saveGeometry());
    settings.setValue(QStringLiteral("state"), saveState());
    settings.setValue(QStringLiteral("splitter"), m_ui->splitter->saveState());
}

MainWindow::~MainWindow()
{
    m_pipeline.reset(); // cancels and waits for its workers
    m_countsWatcher.waitForFinished();
    m_verifyWatcher.waitForFinished();
}

void MainWindow::setFilter(FrameFilter filter)
{
    m_ui->filterCombo->setCurrentIndex(m_ui->filterCombo->findData(int(filter)));
    m_frames.setFilter(filter);
    showReviewProgress();
    if (m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
    else
        showRow(-1);
}

void MainWindow::fillFilterCombo()
{
    for (int i = 0; i < m_ui->filterCombo->count(); ++i)
        m_ui->filterCombo->setItemText(
            i, QCoreApplication::translate("MainWindow", filterEntries[i].text));
}

void MainWindow::updateFilterCountsLater()
{
    if (!m_store.isOpen())
        return;
    if (m_countsWatcher.isRunning()) {
        m_countsAgain = true; // one more round once this one is in
        return;
    }
    m_countsWatcher.setFuture(QtConcurrent::run(&ProjectStore::filterCountsOf, m_store.filePath()));
}

void MainWindow::showReviewProgress()
{
    if (!m_store.isOpen() || m_counts.size() < 2 * kFrameFilterCount) {
        m_reviewProgress->clear();
        return;
    }
    const int filter = int(m_frames.filter());
    const int all = int(FrameFilter::All);
    const QString view = m_ui->filterCombo->itemText(m_ui->filterCombo->findData(filter))
                             .section(QStringLiteral(" ("), 0, 0);
    QString text =
        tr("Reviewed %1 of %2").arg(m_counts[kFrameFilterCount + all]).arg(m_counts[all]);
    if (m_frames.filter() != FrameFilter::All)
        text = tr("%1: %2 of %3 reviewed · all frames: %4 of %5")
                   .arg(view)
                   .arg(m_counts[kFrameFilterCount + filter])
                   .arg(m_counts[filter])
                   .arg(m_counts[kFrameFilterCount + all])
                   .arg(m_counts[all]);
    m_reviewProgress->setText(text);
}

void MainWindow::showFilterCounts(const QList<int> &counts)
{
    m_counts = counts;
    for (int i = 0; i < m_ui->filterCombo->count(); ++i) {
        const int filter = m_ui->filterCombo->itemData(i).toInt();
        m_ui->filterCombo->setItemText(
            i, QStringLiteral("%1 (%2)")
                   .arg(QCoreApplication::translate("MainWindow", filterEntries[i].text))
                   .arg(counts.value(filter)));
    }
    showReviewProgress();
}

void MainWindow::showRow(int row)
{
    m_typedId.clear();
    if (row < 0 || row >= m_frames.rowCount()) {
        m_canvas->clear();
        m_currentFrameId = 0;
        m_currentLabels.clear();
        m_labelPanel->setLabels({}, {}, 0);
        m_zoomLabel->clear();
        m_ui->frameInfo->setText(m_store.isOpen() ? tr("No frame in this view.")
                                                  : tr("No project open."));
        return;
    }
    const Frame frame = m_frames.frameAt(row);
    m_currentFrameId = frame.id;
    QString error;
    const QImage image = m_images.image(m_store.absolutePath(frame.path), &error);
    m_currentLabels = m_store.labels(frame.id);
    if (image.isNull()) {
        m_canvas->clear();
        m_ui->frameInfo->setText(
            tr("%1: %2").arg(frame.displayName, error.isEmpty() ? frame.error : error));
    } else {
        m_canvas->showFrame(image, m_currentLabels, m_session->markers());
        m_canvas->setIgnoredMarkers(m_store.ignoredMarkers(frame.id));
        m_canvas->setReviewHints(m_store.reviewHints(frame.id));
        refreshCurrentLabels();
    }
    // Decode the neighbours while the person looks at this one.
    QStringList upcoming;
    for (int r : {row + 1, row + 2, row - 1})
        if (r >= 0 && r < m_frames.rowCount())
            upcoming << m_store.absolutePath(m_frames.frameAt(r).path);
    m_images.prefetch(upcoming);
}

void MainWindow::refreshCurrentLabels()
{
    const std::optional<Frame> frame = m_store.frame(m_currentFrameId);
    if (!frame)
        return;
    QStringList ids;
    for (const Label &l : m_currentLabels)
        if (l.status != LabelStatus::Rejected)
            ids << QString::number(l.markerId);
    // What the person reviews by first (state, flags, labels), the picture's details last: the
    // header is one line, and a narrow window cuts its end off.
    const QString flags = FlagWords::names(frame->flags).join(QStringLiteral(", ")).toHtmlEscaped();
    QString text;
    if (frame->detectState == DetectState::Pending) {
        text = tr("<b>%1</b> — not annotated yet").arg(frame->displayName.toHtmlEscaped());
    } else {
        text = tr("<b>%1</b> — <b>%2</b>")
                   .arg(frame->displayName.toHtmlEscaped(), keyword(frame->reviewState));
        // A reviewed frame is out of the review queue; its flags stay visible as what the
        // detector said.
        if (!frame->flags.isEmpty())
            text += frame->reviewState == ReviewState::Unreviewed
                        ? tr(" — <span style='color:#d55e00'>%1</span>").arg(flags)
                        : tr(" — was flagged: %1").arg(flags);
        text +=
            tr(" — labels: %1").arg(ids.isEmpty() ? tr("none") : ids.join(QStringLiteral(", ")));
    }
    if (frame->sequenceId > 0)
        text += tr(" — sequence %1, frame %2").arg(frame->sequenceId).arg(frame->sequenceIndex + 1);
    if (frame->detectState != DetectState::Pending)
        text += tr(" — %1×%2 — sharpness %3")
                    .arg(frame->width)
                    .arg(frame->height)
                    .arg(frame->sharpness, 0, 'f', 0);
    QString origin; // a bag's frame: where and when it was recorded
    if (frame->bag)
        origin =
            tr("<br>%1, topic %2, recorded %3 (header stamp %4 ns, frame_id %5)")
                .arg(frame->bag->bagPath.toHtmlEscaped(), frame->bag->topic.toHtmlEscaped(),
                     QDateTime::fromMSecsSinceEpoch(frame->bag->timestampNs / 1'000'000, Qt::UTC)
                         .toString(Qt::ISODateWithMs))
                .arg(frame->bag->stampNs)
                .arg(frame->bag->frameId.toHtmlEscaped());
    m_ui->frameInfo->setText(text);
    // One line that does not push the image down; all of it, and why each flag is set, here.
    QString tip = text + origin;
    if (!frame->flags.isEmpty())
        tip += QStringLiteral("<br><br>") +
               FlagWords::explained(*frame, detectorConfigOf(m_store).params.gate.lowSharpness)
                   .toHtmlEscaped()
                   .replace(u'\n', QStringLiteral("<br>"));
    m_ui->frameInfo->setToolTip(tip);
    m_labelPanel->setLabels(m_currentLabels, m_session ? m_session->markers() : MarkerSet(),
                            m_canvas->ignoredMarkerCount());
}

void MainWindow::onFrameChanged(qint64 frameId)
{
    m_frames.refreshFrame(frameId);
    m_countsTimer.start();
    if (frameId != m_currentFrameId && m_navigateOnChange) { // undo/redo show what they changed
        if (m_frames.rowOf(frameId) < 0)
            setFilter(FrameFilter::All); // the frame is outside this view: show every frame
        goToFrame(frameId);
    }
    if (frameId == m_currentFrameId) {
        m_currentLabels = m_store.labels(frameId);
        m_canvas->setLabels(m_currentLabels);
        refreshCurrentLabels();
    }
}

void MainWindow::showMessage(const QString &text, bool error)
{
    statusBar()->setStyleSheet(error ? QStringLiteral("color: #c0392b") : QString());
    statusBar()->showMessage(text, error ? 15000 : 6000);
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    saveLayout();
    cancelBackgroundWork();
    event->accept();
}

} // namespace markerlabel
