#include "mainwindow.h"

#include "canvas/framecanvas.h"
#include "media/imageio.h"
#include "ui_mainwindow.h"

#include <QFileDialog>
#include <QMessageBox>

namespace markerlabel {

MainWindow::MainWindow(QWidget *parent)
    : QMainWindow(parent)
    , m_ui(std::make_unique<Ui::MainWindow>())
{
    m_ui->setupUi(this);
    setWindowIcon(QIcon(QStringLiteral(":/icons/markerlabel.svg")));
    m_canvas = new FrameCanvas(m_ui->canvasHost);
    m_canvas->setObjectName(QStringLiteral("frameCanvas"));
    m_ui->canvasLayout->addWidget(m_canvas, 1);
    m_ui->splitter->setStretchFactor(1, 1);
    m_ui->splitter->setSizes({260, 1020});
    m_ui->frameList->setModel(&m_frames);
    connect(m_ui->frameList->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex &current) { showFrameAt(current); });
    connect(m_ui->actionOpen, &QAction::triggered, this, &MainWindow::chooseProject);
    connect(m_ui->actionQuit, &QAction::triggered, this, &QWidget::close);
}

MainWindow::~MainWindow() = default;

bool MainWindow::openProject(const QString &file, QString *error)
{
    QString message;
    if (!m_store.open(file, ProjectStore::OpenMode::OpenExisting, &message)) {
        if (error)
            *error = message;
        statusBar()->showMessage(message);
        return false;
    }
    m_markers = m_store.markerSet().value_or(MarkerSet());
    m_frames.reload(m_store);
    setWindowTitle(tr("%1 — MarkerLabel").arg(QFileInfo(file).fileName()));
    const ProjectCounts counts = m_store.counts();
    statusBar()->showMessage(tr("%1 frames, %2 labels, %3 need review")
                                 .arg(counts.frames)
                                 .arg(counts.labels)
                                 .arg(counts.needsReview));
    if (m_frames.rowCount() > 0)
        m_ui->frameList->setCurrentIndex(m_frames.index(0));
    return true;
}

void MainWindow::chooseProject()
{
    const QString file = QFileDialog::getOpenFileName(this, tr("Open Project"), QString(),
                                                      tr("MarkerLabel projects (*.mlproj);;All files (*)"));
    QString error;
    if (!file.isEmpty() && !openProject(file, &error))
        QMessageBox::warning(this, tr("Cannot open project"), error);
}

void MainWindow::showFrameAt(const QModelIndex &index)
{
    if (!index.isValid()) {
        m_canvas->clear();
        m_currentFrameId = 0;
        m_currentLabels.clear();
        return;
    }
    const Frame &frame = m_frames.frameAt(index.row());
    m_currentFrameId = frame.id;
    QString error;
    const QImage image = loadDisplayImage(m_store.absolutePath(frame.path), &error);
    m_currentLabels = m_store.labels(frame.id);
    const QList<Label> &labels = m_currentLabels;
    if (image.isNull()) {
        m_canvas->clear();
        m_ui->frameInfo->setText(tr("%1: %2").arg(frame.displayName, error));
        return;
    }
    m_canvas->showFrame(image, labels, m_markers);
    QStringList ids;
    for (const Label &l : labels)
        ids << QString::number(l.markerId);
    m_ui->frameInfo->setText(tr("%1 — %2×%3 — sharpness %4 — labels: %5%6")
                                 .arg(frame.displayName)
                                 .arg(image.width())
                                 .arg(image.height())
                                 .arg(frame.sharpness, 0, 'f', 0)
                                 .arg(ids.isEmpty() ? tr("none") : ids.join(QStringLiteral(", ")))
                                 .arg(frame.flags.isEmpty() ? QString() : tr(" — flags: %1").arg(frame.flags.join(QStringLiteral(", ")))));
}

} // namespace markerlabel
