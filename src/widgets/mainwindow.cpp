#include "mainwindow.h"

#include "appsettings.h"
#include "canvas/framecanvas.h"
#include "canvas/legendwidget.h"
#include "detection/framedetector.h"
#include "detection/markersnap.h"
#include "dialogs/evaluationdialog.h"
#include "dialogs/exportdialog.h"
#include "dialogs/idpicker.h"
#include "dialogs/settingsdialog.h"
#include "helpoverlay.h"
#include "jobs/annotatepipeline.h"
#include "labelpanel.h"
#include "media/duplicatefinder.h"
#include "media/imageio.h"
#include "review/flagwords.h"
#include "review/reviewsession.h"
#include "shortcuts.h"
#include "startpage.h"
#include "ui_mainwindow.h"

#include <QCloseEvent>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QJsonDocument>
#include <QKeyEvent>
#include <QLabel>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QTableWidget>
#include <QThread>
#include <QToolBar>
#include <QtConcurrent/QtConcurrentRun>

#include <utility>

namespace markerlabel {

namespace {
constexpr int kMaxRecent = 8;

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
};

Corners cornersOf(const QRectF &box)
{
    return {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
}

// The project's own detector settings; the person's defaults for a project not annotated yet.
DetectorConfig detectorConfigOf(const ProjectStore &store)
{
    DetectorConfig config = store.detectorConfig().value_or(AppSettings::detectorDefaults());
    config.markers = store.markerSetOrDefault();
    return config;
}
} // namespace

MainWindow::MainWindow(QWidget *parent)
    : QMainWindow(parent)
    , m_ui(std::make_unique<Ui::MainWindow>())
{
    m_ui->setupUi(this);
    setWindowIcon(QIcon(QStringLiteral(":/icons/markerlabel.svg")));
    m_canvas = new FrameCanvas(m_ui->canvasHost);
    m_canvas->setObjectName(QStringLiteral("frameCanvas"));
    m_ui->canvasLayout->addWidget(m_canvas, 1);
    m_start = new StartPage(m_ui->canvasHost);
    m_ui->canvasLayout->addWidget(m_start, 1);
    connect(m_start, &StartPage::openProjectClicked, this, &MainWindow::chooseProject);
    connect(m_start, &StartPage::openFolderClicked, this, [this] { chooseImport(false); });
    connect(m_start, &StartPage::openVideoClicked, this, [this] { chooseImport(true); });
    connect(m_start, &StartPage::recentChosen, this, [this](const QString &file) {
        QString error;
        if (!openProject(file, &error))
            QMessageBox::warning(this, tr("Cannot open project"), error);
    });
    m_ui->splitter->setStretchFactor(1, 1);
    m_ui->splitter->setSizes({280, 1000});
    m_ui->frameList->setModel(&m_frames);
    m_ui->frameList->setTextElideMode(Qt::ElideMiddle); // long video frame names keep their ends
    connect(m_canvas, &FrameCanvas::zoomChanged, this, [this](double zoom) {
        m_zoomLabel->setText(m_currentFrameId ? tr("Zoom %1 %").arg(qRound(zoom * 100))
                                              : QString());
    });

    // The frame's labels and the legend, beside the canvas; View toggles them, the layout is kept.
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
    m_help = new HelpOverlay(this);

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

    connect(m_ui->actionOpen, &QAction::triggered, this, &MainWindow::chooseProject);
    connect(m_ui->actionImportFolder, &QAction::triggered, this, [this] { chooseImport(false); });
    connect(m_ui->actionImportVideo, &QAction::triggered, this, [this] { chooseImport(true); });
    connect(m_ui->actionAnnotate, &QAction::triggered, this, &MainWindow::annotatePending);
    connect(m_ui->actionExport, &QAction::triggered, this, &MainWindow::openExportDialog);
    connect(m_ui->actionEvaluate, &QAction::triggered, this, &MainWindow::openEvaluationDialog);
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

    buildActions();
    buildToolBar();
    applyShortcuts();

    // Digits typed anywhere in the window go to the selected label's ID.
    m_ui->frameList->installEventFilter(this);
    m_labelPanel->table()->installEventFilter(this);
    m_canvas->installEventFilter(this);
    m_canvas->viewport()->installEventFilter(this);
    m_ui->filterCombo->installEventFilter(this);
    m_ui->sortCombo->installEventFilter(this);
    m_ui->filterCombo->view()->installEventFilter(this);
    m_ui->sortCombo->view()->installEventFilter(this);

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
    restoreLayout();
    updateStartPage();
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

QAction *MainWindow::reviewAction(const QString &name) const
{
    return m_actions.value(name);
}

void MainWindow::buildActions()
{
    const QHash<QString, std::function<void()>> handlers{
        {"accept_next", [this] { acceptAndNext(); }},
        {"next", [this] { step(1); }},
        {"previous", [this] { step(-1); }},
        {"next_flagged", [this] { nextFlagged(); }},
        {"next_label", [this] { m_canvas->selectNextLabel(1); }},
        {"previous_label", [this] { m_canvas->selectNextLabel(-1); }},
        {"pick_id", [this] { pickIdForSelected(); }},
        {"delete_label",
         [this] {
             const std::optional<Label> label = m_store.label(m_canvas->selectedLabelId());
             if (!m_session || !label)
                 return showMessage(tr("Select a label first (Tab, or click it)."));
             if (m_session->deleteLabel(label->id))
                 showMessage(tr("Deleted label %1 (Ctrl+Z brings it back).").arg(label->markerId));
         }},
        {"reject_label",
         [this] {
             const std::optional<Label> label = m_store.label(m_canvas->selectedLabelId());
             if (!m_session || !label)
                 return showMessage(tr("Select a label first (Tab, or click it)."));
             if (m_session->rejectLabel(label->id))
                 showMessage(tr("Rejected label %1.").arg(label->markerId));
         }},
        {"draw_box",
         [this] {
             if (m_currentFrameId) {
                 m_canvas->setDrawMode(true);
                 showMessage(tr("Drag a box around the marker; then pick its ID."));
             }
         }},
        {"draw_corners",
         [this] {
             if (m_currentFrameId) {
                 m_canvas->setCornerMode(true);
                 showMessage(tr("Click the marker's four corners: the printed top-left first, then "
                                "clockwise. Esc cancels."));
             }
         }},
        {"accept_suggestions",
         [this] {
             if (m_session && m_currentFrameId && !m_session->acceptSuggestions(m_currentFrameId))
                 showMessage(tr("No suggestions in this frame."));
         }},
        // Like Space, a verdict on the frame moves on to the next one.
        {"mark_negative",
         [this] {
             if (m_session && m_currentFrameId &&
                 m_session->setFrameState(m_currentFrameId, ReviewState::Negative))
                 step(1);
         }},
        {"mark_excluded",
         [this] {
             if (m_session && m_currentFrameId &&
                 m_session->setFrameState(m_currentFrameId, ReviewState::Excluded))
                 step(1);
         }},
        {"undo",
         [this] {
             if (!m_session)
                 return;
             const QString what = m_session->undoStack()->undoText();
             if (!m_session->undoStack()->canUndo())
                 return showMessage(tr("Nothing to undo."));
             withUndoNavigation([this] { m_session->undoStack()->undo(); });
             showMessage(tr("Undone: %1").arg(what));
         }},
        {"redo",
         [this] {
             if (!m_session)
                 return;
             const QString what = m_session->undoStack()->redoText();
             if (!m_session->undoStack()->canRedo())
                 return showMessage(tr("Nothing to redo."));
             withUndoNavigation([this] { m_session->undoStack()->redo(); });
             showMessage(tr("Redone: %1").arg(what));
         }},
        {"toggle_labels", [this] { setLabelsShown(!m_canvas->labelsVisible()); }},
        {"fit", [this] { m_canvas->fitToWindow(); }},
        {"actual_size", [this] { m_canvas->zoomActualSize(); }},
        {"hard_examples",
         [this] {
             m_ui->sortCombo->setCurrentIndex(m_ui->sortCombo->findData(int(FrameSort::Sharpness)));
             m_frames.setFrameSort(FrameSort::Sharpness);
             setFilter(FrameFilter::HardExamples);
         }},
        {"help", [this] { m_help->toggle(); }},
    };
    const QStringList viewActions{"toggle_labels", "fit", "actual_size", "hard_examples", "help"};
    for (const ShortcutSpec &spec : Shortcuts::specs()) {
        auto *action = new QAction(spec.text(), this);
        action->setObjectName(spec.name);
        action->setShortcutContext(Qt::WindowShortcut);
        connect(action, &QAction::triggered, this, handlers.value(spec.name));
        addAction(action);
        (viewActions.contains(spec.name) ? m_ui->menuView : m_ui->menuEdit)->addAction(action);
        m_actions.insert(spec.name, action);
    }
}

void MainWindow::buildToolBar()
{
    m_toolBar = addToolBar(tr("Main"));
    m_toolBar->setObjectName(QStringLiteral("mainToolBar"));
    m_toolBar->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    m_toolBar->setMovable(false);
    for (QAction *action : {m_ui->actionOpen, m_ui->actionImportFolder, m_ui->actionExport})
        m_toolBar->addAction(action);
    m_ui->actionOpen->setIconText(tr("Open"));
    m_ui->actionImportFolder->setIconText(tr("Import"));
    m_ui->actionExport->setIconText(tr("Export"));
    m_toolBar->addSeparator();
    // Short names on the buttons; the tooltip has the whole text and the keys.
    const std::pair<const char *, const char *> review[] = {
        {"previous", QT_TR_NOOP("Previous")}, {"accept_next", QT_TR_NOOP("Accept")},
        {"next", QT_TR_NOOP("Next")},         {"next_flagged", QT_TR_NOOP("Next flagged")},
        {"draw_box", QT_TR_NOOP("Draw")},     {"mark_negative", QT_TR_NOOP("Negative")},
        {"undo", QT_TR_NOOP("Undo")},         {"toggle_labels", QT_TR_NOOP("Labels")},
        {"fit", QT_TR_NOOP("Fit")},           {"help", QT_TR_NOOP("Keys")},
    };
    for (const auto &[name, text] : review) {
        QAction *action = m_actions.value(QString::fromLatin1(name));
        action->setIconText(tr(text));
        m_toolBar->addAction(action);
    }
    refreshToolBarIcons();
}

void MainWindow::refreshToolBarIcons()
{
    // Only the style's coloured icons: its title-bar glyphs are black on the dark palette too, so
    // Labels and Fit are text only.
    QStyle *st = style();
    const std::pair<QAction *, QStyle::StandardPixmap> icons[] = {
        {m_ui->actionOpen, QStyle::SP_DialogOpenButton},
        {m_ui->actionImportFolder, QStyle::SP_DirOpenIcon},
        {m_ui->actionExport, QStyle::SP_DialogSaveButton},
        {m_actions.value(QStringLiteral("previous")), QStyle::SP_ArrowLeft},
        {m_actions.value(QStringLiteral("accept_next")), QStyle::SP_DialogApplyButton},
        {m_actions.value(QStringLiteral("next")), QStyle::SP_ArrowRight},
        {m_actions.value(QStringLiteral("next_flagged")), QStyle::SP_MessageBoxWarning},
        {m_actions.value(QStringLiteral("draw_box")), QStyle::SP_FileDialogNewFolder},
        {m_actions.value(QStringLiteral("mark_negative")), QStyle::SP_DialogNoButton},
        {m_actions.value(QStringLiteral("undo")), QStyle::SP_ArrowBack},
        {m_actions.value(QStringLiteral("help")), QStyle::SP_DialogHelpButton},
    };
    for (const auto &[action, icon] : icons)
        action->setIcon(st->standardIcon(icon, nullptr, this));
}

void MainWindow::applyShortcuts()
{
    for (const ShortcutSpec &spec : Shortcuts::specs()) {
        QAction *action = m_actions.value(spec.name);
        action->setShortcuts(Shortcuts::keys(spec.name));
        QStringList keys;
        for (const QKeySequence &k : action->shortcuts())
            keys << k.toString(QKeySequence::NativeText);
        action->setToolTip(keys.isEmpty()
                               ? spec.text()
                               : tr("%1 (%2)").arg(spec.text(), keys.join(QStringLiteral(", "))));
    }
}

void MainWindow::setLabelsShown(bool shown)
{
    m_canvas->setLabelsVisible(shown);
    m_hiddenLabel->setVisible(!shown);
    showMessage(
        shown ? tr("Labels shown.")
              : tr("Labels hidden: H shows them again; Space accepts only what you can see."));
}

void MainWindow::withUndoNavigation(const std::function<void()> &work)
{
    m_navigateOnChange = true;
    work();
    m_navigateOnChange = false;
}

bool MainWindow::openProject(const QString &file, QString *error)
{
    m_pipeline.reset(); // its frames belong to the project being closed
    m_session.reset();
    m_frames.setStore(nullptr);
    m_images.clear();
    QString message;
    // A 100k-frame project opens at once; its quick_check (half a second) runs on a worker and
    // closes the project again if the file is damaged.
    m_store.setVerifyOnOpen(false);
    if (!m_store.open(file, ProjectStore::OpenMode::OpenExisting, &message)) {
        if (error)
            *error = message;
        showMessage(message, true);
        updateStartPage();
        return false;
    }
    updateStartPage();
    m_verifying = m_store.filePath();
    m_verifyWatcher.setFuture(QtConcurrent::run(&ProjectStore::verifyFile, m_verifying));
    m_session = std::make_unique<ReviewSession>(&m_store);
    connect(m_session.get(), &ReviewSession::frameChanged, this, &MainWindow::onFrameChanged);
    connect(m_session.get(), &ReviewSession::editFailed, this,
            [this](const QString &m) { showMessage(m, true); });
    m_frames.setStore(&m_store);
    fillFilterCombo();
    updateFilterCountsLater();
    setWindowTitle(tr("%1 — MarkerLabel").arg(QFileInfo(file).fileName()));
    addRecent(m_store.filePath());
    const ProjectCounts counts = m_store.counts();
    showMessage(tr("%1 frames, %2 labels, %3 need review")
                    .arg(counts.frames)
                    .arg(counts.labels)
                    .arg(counts.needsReview));
    if (m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
    else
        showRow(-1);
    return true;
}

bool MainWindow::openPath(const QString &path, QString *error)
{
    const QFileInfo info(path);
    auto refuse = [&](const QString &message) {
        if (error)
            *error = message;
        showMessage(message, true);
        return false;
    };
    // A project is told by its content, not its name (x.db made by the CLI is one).
    if (ProjectStore::isProjectFile(path) ||
        info.suffix().compare(QLatin1String("mlproj"), Qt::CaseInsensitive) == 0)
        return openProject(path, error);
    if (!info.exists())
        return refuse(tr("%1 does not exist").arg(path));
    if (info.isFile() && !hasImageSuffix(path) && !hasVideoSuffix(path)) {
        QFile file(path);
        const bool sqlite =
            file.open(QIODevice::ReadOnly) && file.read(16) == QByteArray("SQLite format 3\0", 16);
        return refuse(sqlite ? tr("%1 is an SQLite file but not a MarkerLabel project").arg(path)
                             : tr("%1: unsupported file type '.%2' (images: %3; videos: %4)")
                                   .arg(path, info.suffix(), imageSuffixes().join(u' '),
                                        videoSuffixes().join(u' ')));
    }
    const QString base = info.isDir() ? info.absoluteFilePath()
                                      : QDir(info.absolutePath()).filePath(info.completeBaseName());
    const QString project = base + QStringLiteral(".mlproj");
    if (!QFileInfo::exists(project)) {
        ProjectStore fresh;
        QString message;
        if (!fresh.open(project, ProjectStore::OpenMode::CreateIfMissing, &message) ||
            !fresh.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll")))) {
            if (error)
                *error = message;
            showMessage(message, true);
            return false;
        }
    }
    if (!openProject(project, error))
        return false;
    importAndAnnotate({info.absoluteFilePath()});
    return true;
}

bool MainWindow::isBusy() const
{
    return m_pipeline && m_pipeline->isRunning();
}

void MainWindow::cancelBackgroundWork()
{
    if (isBusy())
        m_pipeline->cancel();
}

void MainWindow::importAndAnnotate(const QStringList &inputs)
{
    if (!m_store.isOpen() || isBusy()) {
        showMessage(isBusy() ? tr("Still working; wait or cancel first.")
                             : tr("Open a project first."),
                    true);
        return;
    }
    startPipeline(inputs);
}

void MainWindow::annotatePending()
{
    if (m_store.isOpen() && !isBusy())
        startPipeline({});
}

// Import (when there are inputs) → detect → sequences → suggestions, the CLI's path too.
void MainWindow::startPipeline(const QStringList &inputs)
{
    QString error;
    std::shared_ptr<const FrameDetector> detector =
        FrameDetector::create(detectorConfigOf(m_store), &error);
    if (!detector) {
        showMessage(error, true);
        emit backgroundWorkFinished();
        return;
    }
    // Recorded like the CLI does, so the report shows it and later runs use the same settings.
    if (!m_store.detectorRecord() && !m_store.setDetectorConfig(detector->config()))
        showMessage(tr("Cannot write %1: %2").arg(m_store.filePath(), m_store.lastError()), true);
    AnnotatePipelineOptions options;
    options.inputs = inputs;
    options.threads = QThread::idealThreadCount();
    m_pipeline.reset(); // the last run's results were shown when it finished
    m_pipeline = std::make_unique<AnnotatePipeline>(&m_store, detector, options);
    connect(m_pipeline.get(), &Job::progress, this, [this](int done, int total) {
        setBusy(m_pipeline->title(), done, total);
        if (!m_pipeline->detectionStarted())
            return;
        const AnnotateSummary &sofar = m_pipeline->summary();
        showMessage(tr("Annotating: %1 of %2 frames, %3 labels, %4 need review so far")
                        .arg(done)
                        .arg(total)
                        .arg(sofar.labels)
                        .arg(sofar.needsReview));
        emit framesAnnotated(done, total);
    });
    connect(m_pipeline.get(), &AnnotatePipeline::framesImported, this,
            &MainWindow::onFramesImported);
    connect(m_pipeline.get(), &AnnotatePipeline::framesSaved, this, &MainWindow::onFramesAnnotated);
    connect(m_pipeline.get(), &Job::finished, this, &MainWindow::onPipelineFinished,
            Qt::QueuedConnection);
    setBusy(m_pipeline->title(), 0, 0);
    m_pipeline->start();
}

void MainWindow::onFramesImported()
{
    const ImportOutcome &outcome = m_pipeline->imported();
    const ImportResult &result = outcome.result;
    if (!outcome.storeError.isEmpty())
        showMessage(outcome.storeError, true);
    if (!result.problems.isEmpty()) {
        QStringList lines;
        for (const ImportProblem &p : result.problems)
            lines << QStringLiteral("%1: %2").arg(p.file, p.message);
        showMessage(tr("%1 inputs could not be imported: %2")
                        .arg(result.problems.size())
                        .arg(lines.join(QStringLiteral("; "))),
                    true);
    }
    if (!result.notes.isEmpty() && result.problems.isEmpty())
        showMessage(result.notes.size() == 1 ? result.notes.first()
                                             : tr("%1 images were left out: %2")
                                                   .arg(result.notes.size())
                                                   .arg(result.notes.join(QStringLiteral("; "))));
    m_frames.refresh();
    updateFilterCountsLater();
    // The first frame is there to look at while the rest is annotated.
    if (m_frames.rowOf(m_currentFrameId) < 0 && m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
}

void MainWindow::onPipelineFinished()
{
    clearBusy();
    if (!m_pipeline->detectionStarted()) { // stopped while importing
        if (m_pipeline->hasFailed())
            showMessage(m_pipeline->errorString(), true);
        else
            showMessage(
                tr("Import cancelled after %1 new frames.").arg(m_pipeline->imported().added));
        emit backgroundWorkFinished();
        return;
    }
    const AnnotateSummary summary = m_pipeline->summary();
    const qint64 keep = m_currentFrameId;
    m_frames.refresh();
    updateFilterCountsLater();
    if (keep)
        goToFrame(keep);
    if (!m_currentFrameId && m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
    if (!summary.storeError.isEmpty())
        showMessage(summary.storeError, true);
    else
        showMessage(tr("Annotated %1 frames (%2 labels, %3 failed)%4")
                        .arg(summary.processed)
                        .arg(summary.labels)
                        .arg(summary.failed)
                        .arg(summary.cancelled ? tr("; cancelled, run Annotate again to finish")
                                               : QString()));
    emit backgroundWorkFinished();
}

void MainWindow::onFramesAnnotated(const QList<qint64> &frameIds)
{
    for (qint64 id : frameIds)
        m_frames.refreshFrame(id);
    if (!m_countsTimer.isActive())
        m_countsTimer.start(); // a steady stream of batches still updates the counts
    if (frameIds.contains(m_currentFrameId))
        onFrameChanged(m_currentFrameId);
    else if (!m_currentFrameId && m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
}

void MainWindow::setBusy(const QString &what, int done, int total)
{
    m_progress->setVisible(true);
    m_cancel->setVisible(true);
    m_progress->setRange(0, std::max(0, total));
    m_progress->setValue(done);
    m_progress->setFormat(QStringLiteral("%1 %v/%m").arg(what));
}

void MainWindow::clearBusy()
{
    m_progress->setVisible(false);
    m_cancel->setVisible(false);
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
        refreshCurrentLabels();
    }
    // Decode the neighbours while the person looks at this one.
    QStringList upcoming;
    for (int r : {row + 1, row + 2, row - 1})
        if (r >= 0 && r < m_frames.rowCount())
            upcoming << m_store.absolutePath(m_frames.frameAt(r).path);
    m_images.prefetch(upcoming);
    emit frameShown(frame.id);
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
    QString text = tr("<b>%1</b> — %2×%3 — sharpness %4 — <b>%5</b> — labels: %6")
                       .arg(frame->displayName.toHtmlEscaped())
                       .arg(frame->width)
                       .arg(frame->height)
                       .arg(frame->sharpness, 0, 'f', 0)
                       .arg(keyword(frame->reviewState))
                       .arg(ids.isEmpty() ? tr("none") : ids.join(QStringLiteral(", ")));
    if (frame->detectState == DetectState::Pending)
        text = tr("<b>%1</b> — not annotated yet").arg(frame->displayName.toHtmlEscaped());
    if (frame->sequenceId > 0)
        text += tr(" — sequence %1, frame %2").arg(frame->sequenceId).arg(frame->sequenceIndex + 1);
    // A reviewed frame is out of the review queue; its flags stay visible as what the detector
    // said.
    const QString flags = FlagWords::names(frame->flags).join(QStringLiteral(", ")).toHtmlEscaped();
    if (!frame->flags.isEmpty())
        text += frame->reviewState == ReviewState::Unreviewed
                    ? tr(" — <span style='color:#d55e00'>%1</span>").arg(flags)
                    : tr(" — was flagged: %1").arg(flags);
    m_ui->frameInfo->setText(text);
    // One line that does not push the image down; all of it, and why each flag is set, here.
    QString tip = text;
    if (!frame->flags.isEmpty())
        tip += QStringLiteral("<br><br>") +
               FlagWords::explained(*frame, detectorConfigOf(m_store).lowSharpness)
                   .toHtmlEscaped()
                   .replace(u'\n', QStringLiteral("<br>"));
    m_ui->frameInfo->setToolTip(tip);
    m_labelPanel->setLabels(m_currentLabels, m_session ? m_session->markers() : MarkerSet(),
                            m_canvas->ignoredMarkerCount());
}

void MainWindow::step(int delta)
{
    const int row = m_ui->frameList->currentIndex().row() + delta;
    if (row >= 0 && row < m_frames.rowCount())
        m_ui->frameList->setCurrentIndex(m_frames.index(row));
    else
        showMessage(delta > 0 ? tr("Last frame in this view.") : tr("First frame in this view."));
}

void MainWindow::goToFrame(qint64 frameId)
{
    const int row = m_frames.rowOf(frameId);
    if (row >= 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(row));
}

void MainWindow::nextFlagged()
{
    if (!m_store.isOpen())
        return;
    const QList<qint64> flagged = m_store.frameIds(FrameFilter::NeedsReview, m_frames.frameSort());
    const QSet<qint64> wanted(flagged.cbegin(), flagged.cend());
    for (int row = m_ui->frameList->currentIndex().row() + 1; row < m_frames.rowCount(); ++row) {
        if (wanted.contains(m_frames.idAt(row))) {
            m_ui->frameList->setCurrentIndex(m_frames.index(row));
            return;
        }
    }
    showMessage(tr("No flagged frame after this one in this view."));
}

void MainWindow::acceptAndNext()
{
    if (!m_session || !m_currentFrameId)
        return;
    if (!m_canvas->labelsVisible() && !m_currentLabels.isEmpty())
        return showMessage(
            tr("The labels are hidden: H shows them; Space accepts only labels you can see."),
            true);
    m_session->acceptFrame(m_currentFrameId);
    step(1);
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

void MainWindow::onBoxDrawn(const QRectF &box)
{
    addDrawnLabel(cornersOf(box), box);
}

void MainWindow::addDrawnLabel(const Corners &drawn, const QRectF &region)
{
    if (!m_session || !m_currentFrameId)
        return;
    const qint64 frameId = m_currentFrameId;
    auto *picker = new IdPicker(m_session->markers(), this);
    picker->setAttribute(Qt::WA_DeleteOnClose);
    statusBar()->clearMessage(); // the drawing hint is done with
    connect(picker, &IdPicker::picked, this, [this, frameId, drawn, region](int markerId) {
        const std::optional<Frame> frame = m_store.frame(frameId);
        if (!frame)
            return;
        // A box has box corners; the marker's own quad (and its orientation) makes OBB and pose
        // exports right. A crop of the frame: fast enough to wait for.
        QString problem;
        const std::optional<Corners> snapped =
            MarkerSnap::find(detectorConfigOf(m_store), m_store.absolutePath(frame->path), region,
                             markerId, &problem);
        const qint64 id = m_session->addManualLabel(frameId, snapped.value_or(drawn), markerId);
        if (!id)
            return;
        m_canvas->selectLabel(id);
        showMessage(snapped ? tr("Added label %1, snapped to the marker's corners (Ctrl+Z and draw "
                                 "again to keep yours).")
                                  .arg(markerId)
                            : tr("Added label %1 with your corners: no marker %1 was read "
                                 "inside%2. Drag a corner to adjust.")
                                  .arg(markerId)
                                  .arg(problem.isEmpty() ? QString()
                                                         : QStringLiteral(" (%1)").arg(problem)));
    });
    picker->open();
    picker->setInitialText(QString());
    placePicker(picker, region);
}

void MainWindow::placePicker(IdPicker *picker, const QRectF &imageRect)
{
    const QRect onView = m_canvas->mapFromScene(imageRect).boundingRect();
    picker->placeBeside(QRect(m_canvas->viewport()->mapToGlobal(onView.topLeft()), onView.size()));
}

void MainWindow::pickIdForSelected()
{
    const qint64 labelId = m_canvas->selectedLabelId();
    if (!m_session || !labelId)
        return;
    auto *picker = new IdPicker(m_session->markers(), this);
    picker->setAttribute(Qt::WA_DeleteOnClose);
    connect(picker, &IdPicker::picked, this, [this, labelId](int markerId) {
        if (m_session->setLabelMarker(labelId, markerId))
            showMessage(tr("ID set to %1").arg(markerId));
    });
    picker->open();
    picker->setInitialText(QString());
    if (const std::optional<Label> label = m_store.label(labelId)) {
        picker->setCurrentId(label->markerId);
        placePicker(picker, boundingBox(label->corners));
    }
}

void MainWindow::applyTypedId()
{
    bool ok = false;
    const int id = m_typedId.toInt(&ok);
    const qint64 labelId = m_canvas->selectedLabelId();
    m_typedId.clear();
    if (!ok || !labelId || !m_session)
        return;
    if (!m_session->setLabelMarker(labelId, id))
        return; // editFailed shows why
    showMessage(tr("ID set to %1").arg(id));
}

bool MainWindow::eventFilter(QObject *watched, QEvent *event)
{
    if (event->type() != QEvent::KeyPress && event->type() != QEvent::ShortcutOverride)
        return QMainWindow::eventFilter(watched, event);
    auto *key = static_cast<QKeyEvent *>(event);
    // Esc ends drawing wherever the focus is.
    if (event->type() == QEvent::KeyPress && key->key() == Qt::Key_Escape &&
        (m_canvas->drawMode() || m_canvas->cornerMode())) {
        m_canvas->setDrawMode(false);
        m_canvas->setCornerMode(false);
        showMessage(tr("Drawing cancelled."));
        return true;
    }
    const bool typing = !m_typedId.isEmpty();
    const bool editKey = key->key() == Qt::Key_Return || key->key() == Qt::Key_Enter ||
                         key->key() == Qt::Key_Escape || key->key() == Qt::Key_Backspace;
    const bool digit = key->text().size() == 1 && key->text()[0].isDigit() &&
                       !(key->modifiers() & (Qt::ControlModifier | Qt::AltModifier));
    if (event->type() == QEvent::ShortcutOverride) {
        // While an ID is being typed, Enter/Esc/Backspace belong to it, not to their shortcuts.
        if (typing && editKey) {
            event->accept();
            return true;
        }
        // In a dropdown (or its open list) every plain key belongs to it: Enter picks an entry
        // and never also accepts the frame; Space opens the list.
        const bool dropdown = watched == m_ui->filterCombo || watched == m_ui->sortCombo ||
                              watched == m_ui->filterCombo->view() ||
                              watched == m_ui->sortCombo->view();
        if (dropdown &&
            !(key->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier))) {
            event->accept(); // no shortcut; the open list still sees the event and picks its entry
            return false;
        }
        return QMainWindow::eventFilter(watched, event);
    }
    if (digit && m_canvas->selectedLabelId()) {
        m_typedId += key->text();
        const MarkerSet &markers = m_session->markers();
        bool ok = false;
        const int value = m_typedId.toInt(&ok);
        // Apply at once when no longer ID in the whitelist starts with what was typed.
        bool longerExists = false;
        for (int id : markers.whitelist())
            longerExists |=
                QString::number(id).startsWith(m_typedId) && QString::number(id) != m_typedId;
        if (ok && markers.allows(value) && !longerExists)
            applyTypedId();
        else
            showMessage(tr("New ID: %1… (Enter applies, Esc cancels)").arg(m_typedId));
        return true;
    }
    if (typing && editKey) {
        if (key->key() == Qt::Key_Escape) {
            m_typedId.clear();
            showMessage(tr("ID change cancelled."));
        } else if (key->key() == Qt::Key_Backspace) {
            m_typedId.chop(1);
            showMessage(tr("New ID: %1…").arg(m_typedId));
        } else {
            applyTypedId();
        }
        return true;
    }
    return QMainWindow::eventFilter(watched, event);
}

void MainWindow::showMessage(const QString &text, bool error)
{
    statusBar()->setStyleSheet(error ? QStringLiteral("color: #c0392b") : QString());
    statusBar()->showMessage(text, error ? 15000 : 6000);
}

void MainWindow::addRecent(const QString &file)
{
    QSettings settings;
    QStringList recent = settings.value(QStringLiteral("recentProjects")).toStringList();
    recent.removeAll(file);
    recent.prepend(file);
    settings.setValue(QStringLiteral("recentProjects"), recent.mid(0, kMaxRecent));
    rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList recent = QSettings().value(QStringLiteral("recentProjects")).toStringList();
    for (const QString &file : recent)
        m_recentMenu
            ->addAction(QStringLiteral("%1 — %2").arg(QFileInfo(file).fileName(), file), this,
                        [this, file] { openProject(file); })
            ->setToolTip(file);
    m_recentMenu->setEnabled(!recent.isEmpty());
    if (m_start)
        m_start->setRecent(recent);
}

ExportDialog *MainWindow::openExportDialog()
{
    if (!m_store.isOpen()) {
        showMessage(tr("Open a project first."), true);
        return nullptr;
    }
    auto *dialog = new ExportDialog(&m_store, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &ExportDialog::exportFinished, this, [this] { m_frames.refresh(); });
    dialog->open();
    return dialog;
}

EvaluationDialog *MainWindow::openEvaluationDialog()
{
    if (!m_store.isOpen()) {
        showMessage(tr("Open a project first."), true);
        return nullptr;
    }
    auto *dialog = new EvaluationDialog(&m_store, this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &EvaluationDialog::frameActivated, this, &MainWindow::goToFrameNamed);
    dialog->show();
    return dialog;
}

void MainWindow::goToFrameNamed(const QString &displayName)
{
    for (const Frame &f : m_store.frames()) {
        if (f.displayName != displayName)
            continue;
        if (m_frames.rowOf(f.id) < 0)
            setFilter(FrameFilter::All);
        goToFrame(f.id);
        raise();
        return;
    }
}

void MainWindow::chooseProject()
{
    const QString file = QFileDialog::getOpenFileName(
        this, tr("Open Project"), QString(), tr("MarkerLabel projects (*.mlproj);;All files (*)"));
    QString error;
    if (!file.isEmpty() && !openProject(file, &error))
        QMessageBox::warning(this, tr("Cannot open project"), error);
}

void MainWindow::chooseImport(bool video)
{
    const QString path =
        video ? QFileDialog::getOpenFileName(
                    this, tr("Import Video"), QString(),
                    tr("Videos (*.%1)").arg(videoSuffixes().join(QStringLiteral(" *."))))
              : QFileDialog::getExistingDirectory(this, tr("Import Folder"));
    if (path.isEmpty())
        return;
    if (m_store.isOpen())
        importAndAnnotate({path});
    else
        openPath(path);
}

void MainWindow::dragEnterEvent(QDragEnterEvent *event)
{
    if (event->mimeData()->hasUrls())
        event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent *event)
{
    QStringList paths;
    for (const QUrl &url : event->mimeData()->urls())
        if (url.isLocalFile())
            paths << url.toLocalFile();
    if (paths.isEmpty())
        return;
    event->acceptProposedAction();
    for (const QString &p : paths)
        if (p.endsWith(QLatin1String(".mlproj"), Qt::CaseInsensitive)) {
            openProject(p);
            return;
        }
    if (m_store.isOpen())
        importAndAnnotate(paths);
    else
        openPath(paths.first());
}

void MainWindow::closeEvent(QCloseEvent *event)
{
    saveLayout();
    cancelBackgroundWork();
    event->accept();
}

} // namespace markerlabel
