#pragma once

#include "domain/keywords.h"
#include "jobs/job.h"
#include "project/projectstore.h"

#include <QFutureWatcher>
#include <QThreadPool>

#include <array>
#include <memory>

namespace markerlabel {

class ModelProposer;

// Which frames a model is asked about.
enum class AssistFrames {
    Flagged,    // in the review queue (needs_review): where ArUco failed or was unsure
    Unlabelled, // no label a detector or a person made
    All,        // every annotated frame
};
// Never asked about: frames not yet annotated, and those a person called negative or excluded.
constexpr std::array<std::pair<AssistFrames, const char *>, 3> keywordTable(AssistFrames)
{
    return {{{AssistFrames::Flagged, "flagged"},
             {AssistFrames::Unlabelled, "unlabelled"},
             {AssistFrames::All, "all"}}};
}

struct AssistRequest {
    QString model; // an Ultralytics ONNX export (detect, pose or OBB)
    AssistFrames frames = AssistFrames::Flagged;
    double confidence = 0.5;
    bool verifiedOnly = false;
    int jobs = 1;        // inference threads, each with its own network (OpenCV DNN uses all
                         // cores within one already)
    double nmsIou = 0.7; // Ultralytics' default
};

struct AssistSummary {
    int frames = 0;   // asked about
    int inferred = 0; // ran the model
    int cached = 0;   // the model's detections came from the project's cache
    int failed = 0;
    int suggestions = 0;
    int verified = 0;
    int corrected = 0;
    int unverified = 0;
    int seesMarker = 0;             // frames flagged model_sees_marker
    int disagrees = 0;              // frames flagged model_disagrees
    double inferenceSeconds = 0;    // summed over threads
    double verificationSeconds = 0; // the detector inside the model's boxes, summed over threads
    QString modelName;
    // Frames whose model output was cut to OnnxDetector's limits (the first few).
    static constexpr int kMaxNotes = 5;
    QStringList notes;
    bool cancelled = false;
};

// Model-assisted labelling: runs a trained model on the chosen frames (once per frame and model
// file: detections are cached in the project under the file's SHA-256, so a second run infers
// nothing) and turns what it sees into suggestions of source `model` (ModelProposer), written
// to the project batch by batch as they come. Never a label: a person accepts each.
class AssistJob : public Job
{
    Q_OBJECT
public:
    AssistJob(ProjectStore *store, AssistRequest request, QObject *parent = nullptr);
    ~AssistJob() override;

    const AssistSummary &summary() const { return m_summary; }
    static QList<Frame> framesFor(const ProjectStore &store, AssistFrames which);

signals:
    void framesSaved(const QList<qint64> &frameIds);
    void frameFailed(const QString &displayName, const QString &message);

protected:
    void run() override;
    void onCancel() override;

private:
    struct Task;
    struct Outcome;
    struct Shared;
    bool prepare(QString *error);
    void startNextChunk();
    void onResults(QFutureWatcher<Outcome> *watcher, int begin, int end);
    void onChunkFinished(QFutureWatcher<Outcome> *watcher);
    void finish();

    ProjectStore *m_store;
    AssistRequest m_request;
    std::shared_ptr<Shared> m_shared; // read by the workers
    QList<Frame> m_frames;
    QHash<qint64, QList<Detection>> m_cached;
    qint64 m_setId = 0;
    QThreadPool m_pool;
    QList<QFutureWatcher<Outcome> *> m_active;
    qsizetype m_next = 0;
    int m_done = 0;
    QString m_storeError;
    AssistSummary m_summary;
};

} // namespace markerlabel
