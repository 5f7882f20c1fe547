#include "mainwindow.h"

// The review commands of the window: the action table, the toolbar, the keys, moving between
// frames and labels, drawing and the ID picker.
#include "canvas/framecanvas.h"
#include "detection/markersnap.h"
#include "dialogs/idpicker.h"
#include "helpoverlay.h"
#include "labelpanel.h"
#include "review/reviewsession.h"
#include "shortcuts.h"
#include "ui_mainwindow.h"

#include <QKeyEvent>
#include <QStyle>
#include <QTableWidget>
#include <QToolBar>

namespace markerlabel {

namespace {
Corners cornersOf(const QRectF &box)
{
    return {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
}
} // namespace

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

} // namespace markerlabel
