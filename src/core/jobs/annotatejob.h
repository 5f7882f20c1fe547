#pragma once

#include "detection/framedetector.h"
#include "project/projectstore.h"

#include "jobs/job.h"

#include <QElapsedTimer>
#include <QFutureWatcher>
#include <QThreadPool>

#include <optional>

#include <memory>

namespace markerlabel {

struct AnnotateSummary {
    int processed = 0;
    int failed = 0;
    int labels = 0;
    int needsReview = 0;   // frames the detector put in the review queue
    int suggestions = 0;   // propagated from neighbouring frames of sequences
    int changedImages = 0; // touched frames whose image changed: detected anew, back in review
    bool cancelled = false;
    QString storeError; // set if writing to the project failed; the job stops then
};

// Runs auto-annotation over frames of an open project on a private thread pool and writes each
// result to the store as it arrives (one transaction per batch), so an interrupted run loses at
// most the frames in flight. The job object lives on the store's thread; workers only get
// (id, path) values and return FrameDetection values. At the end the frames are linked:
// sequences rebuilt and suggestions made from neighbouring frames (linkFrames).
// `recheck` frames (ones a person touched) are annotated again only if their image changed
// since (size and time, then the bytes): then their person's labels stay, the detector's are
// new, and the frame goes back to the review queue flagged image_changed.
class AnnotateJob : public Job
{
    Q_OBJECT
public:
    AnnotateJob(ProjectStore *store, std::shared_ptr<const FrameDetector> detector,
                QList<Frame> frames, int threads, QObject *parent = nullptr,
                QList<Frame> recheck = {});
    ~AnnotateJob() override;

    const AnnotateSummary &summary() const { return m_summary; }

    // Sequences from the frames' signatures, then suggestions from neighbouring frames: the step
    // after detection, over the whole project (merge runs it too). Returns the suggestions made.
    static int linkFrames(ProjectStore *store, QString *error);

signals:
    // After each batch is in the store: views refresh these rows at once, not at the end.
    void framesSaved(const QList<qint64> &frameIds);
    void frameFailed(const QString &displayName, const QString &message);

protected:
    void run() override;
    void onCancel() override;

private:
    struct Task {
        qint64 id;
        QString path;
        std::optional<FileIdentity> recheck; // the image as it was when a person touched it
    };
    static FrameDetection detectTask(const FrameDetector &detector, const Task &task);
    void startNextChunk();
    void onResults(QFutureWatcher<FrameDetection> *watcher, int begin, int end);
    void onChunkFinished(QFutureWatcher<FrameDetection> *watcher);
    void saveUnsaved();
    void finish();

    ProjectStore *m_store;
    std::shared_ptr<const FrameDetector> m_detector;
    QList<Frame> m_frames;
    qsizetype m_firstRecheck = 0; // m_frames from here on are rechecks
    QHash<qint64, QString> m_names;
    QThreadPool m_pool;
    QList<QFutureWatcher<FrameDetection> *> m_active;
    QList<FrameDetection> m_unsaved; // results waiting for the next batch write
    QElapsedTimer m_sinceSave;
    std::optional<SerialOpenCvLoops> m_serialOpenCv;
    qsizetype m_next = 0;
    int m_done = 0;
    AnnotateSummary m_summary;
};

} // namespace markerlabel
