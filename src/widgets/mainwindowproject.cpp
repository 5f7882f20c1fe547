#include "mainwindow.h"

#include "dialogs/bagtopicdialog.h"

// The window's project: opening it, importing and annotating it (one AnnotatePipeline job at a
// time), the recent list, drag and drop, the export and evaluation dialogs.
#include "canvas/framecanvas.h"
#include "detection/framedetector.h"
#include "dialogs/assistdialog.h"
#include "dialogs/evaluationdialog.h"
#include "dialogs/exportdialog.h"
#include "jobs/annotatepipeline.h"
#include "jobs/assistjob.h"
#include "media/imageio.h"
#include "review/reviewsession.h"
#include "startpage.h"
#include "ui_mainwindow.h"

#include <QDragEnterEvent>
#include <QFileDialog>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QThread>
#include <QtConcurrent/QtConcurrentRun>

namespace markerlabel {

namespace {
constexpr int kMaxRecent = 8;
} // namespace

bool MainWindow::openProject(const QString &file, QString *error)
{
    m_pipeline.reset(); // its frames belong to the project being closed
    m_assist.reset();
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
    if (info.isFile() && !hasImageSuffix(path) && !hasVideoSuffix(path) &&
        !RosBag::isBagPath(path)) {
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
    return (m_pipeline && m_pipeline->isRunning()) || (m_assist && m_assist->isRunning()) ||
           m_bagScan.isRunning();
}

void MainWindow::cancelBackgroundWork()
{
    if (m_bagScan.isRunning()) { // its listing is dropped when it ends
        m_bagScanInputs.clear();
        clearBusy();
        showMessage(tr("Import cancelled."));
    }
    if (m_pipeline && m_pipeline->isRunning())
        m_pipeline->cancel();
    if (m_assist && m_assist->isRunning())
        m_assist->cancel();
}

void MainWindow::importAndAnnotate(const QStringList &inputs)
{
    if (!m_store.isOpen() || isBusy()) {
        showMessage(isBusy() ? tr("Still working; wait or cancel first.")
                             : tr("Open a project first."),
                    true);
        return;
    }
    if (std::any_of(inputs.cbegin(), inputs.cend(),
                    [](const QString &p) { return RosBag::isBagPath(p); }))
        askBagTopicsThenImport(inputs);
    else
        startPipeline(inputs);
}

void MainWindow::askBagTopicsThenImport(const QStringList &inputs)
{
    QStringList bags;
    for (const QString &p : inputs)
        if (RosBag::isBagPath(p))
            bags << p;
    m_bagScanInputs = inputs;
    setBusy(tr("Reading the bags' topics"), 0, 0);
    m_bagScan.disconnect(this);
    connect(&m_bagScan, &QFutureWatcher<QList<BagListing>>::finished, this, [this] {
        const QStringList scanned = std::exchange(m_bagScanInputs, {});
        if (scanned.isEmpty())
            return; // cancelled
        clearBusy();
        const QList<BagListing> listings = m_bagScan.result();
        const bool choice =
            std::any_of(listings.cbegin(), listings.cend(),
                        [](const BagListing &l) { return l.imageTopicCount() > 1; });
        if (!choice) { // one topic each (or none: the import says so)
            startPipeline(scanned);
            return;
        }
        auto *dialog = new BagTopicDialog(listings, this);
        dialog->setAttribute(Qt::WA_DeleteOnClose);
        connect(dialog, &QDialog::accepted, this, [this, dialog, scanned] {
            if (!isBusy())
                startPipeline(scanned, dialog->chosenTopics());
        });
        dialog->open();
    });
    m_bagScan.setFuture(QtConcurrent::run([bags] {
        QList<BagListing> listings;
        for (const QString &bag : bags)
            listings << RosBag::list(bag, true); // an MCAP summary spares reading it all
        return listings;
    }));
}

void MainWindow::annotatePending()
{
    if (m_store.isOpen() && !isBusy())
        startPipeline({});
}

// Import (when there are inputs) → detect → sequences → suggestions, the CLI's path too.
void MainWindow::startPipeline(const QStringList &inputs,
                               const QHash<QString, QStringList> &bagTopics)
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
    options.import.bagTopicsByBag = bagTopics;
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

AssistDialog *MainWindow::openAssistDialog()
{
    if (!m_store.isOpen() || isBusy()) {
        showMessage(isBusy() ? tr("Still working; wait or cancel first.")
                             : tr("Open a project first."),
                    true);
        return nullptr;
    }
    auto *dialog = new AssistDialog(this);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    connect(dialog, &QDialog::accepted, this, [this, dialog] { startAssist(dialog->request()); });
    dialog->open();
    return dialog;
}

void MainWindow::startAssist(const AssistRequest &request)
{
    if (!m_store.isOpen() || isBusy())
        return;
    m_assist = std::make_unique<AssistJob>(&m_store, request);
    connect(m_assist.get(), &Job::progress, this,
            [this](int done, int total) { setBusy(m_assist->title(), done, total); });
    connect(m_assist.get(), &AssistJob::framesSaved, this, &MainWindow::onFramesAnnotated);
    connect(m_assist.get(), &AssistJob::frameFailed, this,
            [this](const QString &name, const QString &message) {
                showMessage(QStringLiteral("%1: %2").arg(name, message), true);
            });
    connect(m_assist.get(), &Job::finished, this, &MainWindow::onAssistFinished,
            Qt::QueuedConnection);
    setBusy(m_assist->title(), 0, 0);
    m_assist->start();
}

void MainWindow::onAssistFinished()
{
    clearBusy();
    const AssistSummary s = m_assist->summary();
    m_frames.refresh();
    updateFilterCountsLater();
    if (m_currentFrameId)
        onFrameChanged(m_currentFrameId);
    if (m_assist->hasFailed())
        showMessage(m_assist->errorString(), true);
    else
        showMessage(tr("%1 proposed %2 suggestions on %3 frames (%4 verified, %5 with the "
                       "detector's ID, %6 unverified)%7; see the view \"Model suggestions\"")
                        .arg(s.modelName)
                        .arg(s.suggestions)
                        .arg(s.frames)
                        .arg(s.verified)
                        .arg(s.corrected)
                        .arg(s.unverified)
                        .arg(s.cancelled ? tr("; cancelled") : QString()));
    emit backgroundWorkFinished();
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
    QString file = QFileDialog::getOpenFileName(
        this, tr("Open Project"), QString(),
        tr("MarkerLabel projects (*.mlproj);;ROS bags (*.mcap *.db3 *.bag metadata.yaml);;All "
           "files (*)"));
    if (QFileInfo(file).fileName() == u"metadata.yaml") // a rosbag2 folder, picked by its metadata
        file = QFileInfo(file).absolutePath();
    QString error;
    // A project opens; a bag (or an image, a video) becomes the project beside it.
    if (!file.isEmpty() && !openPath(file, &error))
        QMessageBox::warning(this, tr("Cannot open"), error);
}

void MainWindow::chooseImport(ImportKind kind)
{
    QString path;
    if (kind == ImportKind::Video)
        path = QFileDialog::getOpenFileName(
            this, tr("Import Video"), QString(),
            tr("Videos (*.%1)").arg(videoSuffixes().join(QStringLiteral(" *."))));
    else if (kind == ImportKind::Bag) // a rosbag2 folder is picked by its metadata.yaml
        path = QFileDialog::getOpenFileName(
            this, tr("Import ROS Bag"), QString(),
            tr("ROS bags (*.mcap *.db3 *.bag metadata.yaml);;All files (*)"));
    else
        path = QFileDialog::getExistingDirectory(this, tr("Import Folder"));
    if (path.isEmpty())
        return;
    if (QFileInfo(path).fileName() == u"metadata.yaml")
        path = QFileInfo(path).absolutePath();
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

} // namespace markerlabel
