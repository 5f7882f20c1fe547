#pragma once

#include "bag/rosbag.h"
#include "media/framecache.h"
#include "project/projectstore.h"
#include "review/framelistmodel.h"

#include <QFutureWatcher>
#include <QMainWindow>
#include <QTimer>

#include <memory>

namespace Ui {
class MainWindow;
}
class QLabel;
class QProgressBar;
class QPushButton;
class QToolBar;

namespace markerlabel {

class AnnotatePipeline;
class AssistDialog;
class AssistJob;
struct AssistRequest;
class EvaluationDialog;
class ExportDialog;
class FrameCanvas;
class HelpOverlay;
class IdPicker;
class LabelPanel;
class LegendWidget;
class StartPage;
class ReviewSession;

// The review window: filtered frame list on the left, the current frame with its labels on the
// right, every review command on a key. Owns the open project (store, review session, frame
// list model); the canvas and list only show model state and report input. Auto-annotation and
// import run as background jobs with progress and cancel, so the window never blocks.
class MainWindow : public QMainWindow
{
    Q_OBJECT
public:
    explicit MainWindow(QWidget *parent = nullptr);
    ~MainWindow() override;

    bool openProject(const QString &file, QString *error = nullptr);
    // A project opens; a folder, video or image becomes (or extends) the project beside it,
    // named after it, and auto-annotation starts.
    bool openPath(const QString &path, QString *error = nullptr);
    void importAndAnnotate(const QStringList &inputs);
    void annotatePending();
    void cancelBackgroundWork();
    bool isBusy() const;

    FrameListModel *frameModel() { return &m_frames; }
    FrameCanvas *canvas() { return m_canvas; }
    ReviewSession *session() { return m_session.get(); }
    ProjectStore *store() { return &m_store; }
    qint64 currentFrameId() const { return m_currentFrameId; }
    const QList<Label> &currentLabels() const { return m_currentLabels; }
    QAction *reviewAction(const QString &name) const;
    QString typedId() const { return m_typedId; }
    void setFilter(FrameFilter filter);
    ExportDialog *openExportDialog();
    EvaluationDialog *openEvaluationDialog();
    AssistDialog *openAssistDialog();
    // A trained model proposes suggestions on the project's frames, in the background.
    void startAssist(const AssistRequest &request);
    void goToFrameNamed(const QString &displayName);
    LabelPanel *labelPanel() const { return m_labelPanel; }

signals:
    void backgroundWorkFinished();
    void framesAnnotated(int done, int total);   // after the rows of a batch show its results
    void projectDamaged(const QString &message); // the open project failed its check and was closed

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;
    void dragEnterEvent(QDragEnterEvent *event) override;
    void dropEvent(QDropEvent *event) override;
    void closeEvent(QCloseEvent *event) override;
    void showEvent(QShowEvent *event) override;

private:
    void buildActions();
    void applyShortcuts();
    void fillFilterCombo();
    void updateFilterCountsLater(); // in the background, coalescing bursts of edits
    void showFilterCounts(const QList<int> &counts);
    void showReviewProgress();
    void buildToolBar();
    void refreshToolBarIcons();
    void setLabelsShown(bool shown);
    void updateStartPage(); // shown while no project is open
    void placePicker(IdPicker *picker, const QRectF &imageRect);
    void showRow(int row);
    void refreshCurrentLabels();
    void step(int delta);
    void goToFrame(qint64 frameId);
    void nextFlagged();
    void acceptAndNext();
    void onFrameChanged(qint64 frameId);
    void onBoxDrawn(const QRectF &box);
    // A box or four clicked corners and then an ID: snapped to the marker's own corners where the
    // detector, allowed only that ID, reads it inside.
    void addDrawnLabel(const Corners &drawn, const QRectF &region);
    void pickIdForSelected();
    void applyTypedId();
    void showMessage(const QString &text, bool error = false);
    void setBusy(const QString &what, int done, int total);
    void clearBusy();
    void onAssistFinished();
    void addRecent(const QString &file);
    void rebuildRecentMenu();
    void chooseProject();
    enum class ImportKind { Folder, Video, Bag };
    void chooseImport(ImportKind kind);
    // Bags among `inputs` are listed off the GUI thread; where one has several image topics, a
    // dialog asks which; then the pipeline starts.
    void askBagTopicsThenImport(const QStringList &inputs);
    void buildCentralArea();
    void buildDocks();
    void buildStatusBar();
    void buildFrameListControls();
    void connectCanvas();
    void connectMenus();
    void watchBackgroundWork();
    // The project's own detector settings; the person's defaults for a project not annotated yet.
    static DetectorConfig detectorConfigOf(const ProjectStore &store);
    void startPipeline(const QStringList &inputs,
                       const QHash<QString, QStringList> &bagTopics = {});
    void onFramesImported();
    void onPipelineFinished();
    void onFramesAnnotated(const QList<qint64> &frameIds);
    void withUndoNavigation(const std::function<void()> &work);
    void restoreLayout(); // window geometry, toolbars and splitter, from QSettings
    void saveLayout() const;

    std::unique_ptr<Ui::MainWindow> m_ui;
    FrameCanvas *m_canvas = nullptr;
    HelpOverlay *m_help = nullptr;
    QMenu *m_recentMenu = nullptr;
    QProgressBar *m_progress = nullptr;
    QPushButton *m_cancel = nullptr;
    QHash<QString, QAction *> m_actions;
    LabelPanel *m_labelPanel = nullptr;
    LegendWidget *m_legend = nullptr;
    StartPage *m_start = nullptr;
    QToolBar *m_toolBar = nullptr;
    QLabel *m_reviewProgress = nullptr; // "n of N reviewed" in this view and in the project
    QLabel *m_zoomLabel = nullptr;
    QLabel *m_hiddenLabel = nullptr; // says that H has hidden the labels
    bool m_splitterRestored = false;
    QList<int> m_counts; // the last filter counts (see ProjectStore::filterCounts)

    ProjectStore m_store;
    std::unique_ptr<ReviewSession> m_session;
    FrameListModel m_frames;
    FrameCache m_images;
    qint64 m_currentFrameId = 0;
    QList<Label> m_currentLabels;
    QString m_typedId;
    bool m_navigateOnChange = false;
    QTimer m_countsTimer;

    QFutureWatcher<QList<int>> m_countsWatcher;
    QFutureWatcher<QString> m_verifyWatcher; // quick_check of the open project, off the GUI thread
    QString m_verifying;                     // the project it checks
    bool m_countsAgain = false;
    std::unique_ptr<AnnotatePipeline> m_pipeline; // import and annotation, one at a time
    std::unique_ptr<AssistJob> m_assist;          // never beside the pipeline
    QFutureWatcher<QList<BagListing>> m_bagScan;  // the bags' topics, before an import
    QStringList m_bagScanInputs;
};

} // namespace markerlabel
