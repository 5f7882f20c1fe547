#include "jobs/assistjob.h"

#include "export/framecheck.h"
#include "files/contenthash.h"

#include "assist/modelproposer.h"
#include "evaluation/onnxdetector.h"

#include <QCryptographicHash>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QMutex>
#include <QtConcurrent/QtConcurrentMap>

#include <vector>

namespace markerlabel {

namespace {
constexpr qsizetype kChunkSize = 16;
constexpr int kChunksInFlight = 2;
// Inference keeps everything above this, so a later run at another threshold reuses the cache.
constexpr double kInferenceFloor = 0.1;

// A pose model's four keypoints are the marker's corners in MarkerLabel's pose export order
// (TL, TR, BR, BL); an OBB model gives its rotated box.
std::optional<Corners> cornersOf(const ModelDetection &d)
{
    if (d.corners)
        return d.corners;
    if (d.keypoints.size() == 4)
        return Corners{d.keypoints[0], d.keypoints[1], d.keypoints[2], d.keypoints[3]};
    return std::nullopt;
}
} // namespace

struct AssistJob::Task {
    qint64 frameId = 0;
    QString path;
    QList<Label> labels;
    std::optional<QList<Detection>> cached;
    Frame frame; // its image's identity, checked before anything is proposed
};

struct AssistJob::Outcome {
    qint64 frameId = 0;
    bool inferred = false;
    QList<Detection> detections; // to cache, when inferred
    FrameProposals proposals;
    QString error;
    QString note; // where the model's output was cut to its limits
    qint64 inferenceNs = 0;
    qint64 verificationNs = 0;
};

// What every worker reads; the networks are handed out one per running task.
struct AssistJob::Shared {
    QString modelPath;
    QHash<int, int> markerOfClass;
    std::unique_ptr<ModelProposer> proposer;
    ProposalOptions options;
    double floor = kInferenceFloor;
    double nmsIou = 0.7;
    QMutex mutex;
    std::vector<std::unique_ptr<OnnxDetector>> idle;

    std::unique_ptr<OnnxDetector> takeNetwork(QString *error)
    {
        {
            QMutexLocker lock(&mutex);
            if (!idle.empty()) {
                std::unique_ptr<OnnxDetector> net = std::move(idle.back());
                idle.pop_back();
                return net;
            }
        }
        return OnnxDetector::load(modelPath, error);
    }
    void giveBack(std::unique_ptr<OnnxDetector> net)
    {
        QMutexLocker lock(&mutex);
        idle.push_back(std::move(net));
    }

    QList<Detection> infer(const QString &path, QString *error, QString *note)
    {
        std::unique_ptr<OnnxDetector> net = takeNetwork(error);
        if (!net)
            return {};
        QList<Detection> list;
        for (const ModelDetection &d : net->detect(path, floor, nmsIou, error, note)) {
            if (!markerOfClass.contains(d.classIndex)) {
                *error = QStringLiteral("%1: the model output class %2, which has no name")
                             .arg(modelPath)
                             .arg(d.classIndex);
                break;
            }
            list.append({markerOfClass.value(d.classIndex), d.box, d.confidence, cornersOf(d)});
        }
        giveBack(std::move(net));
        return list;
    }

    Outcome process(const Task &task)
    {
        Outcome out;
        out.frameId = task.frameId;
        // The frame's labels (and any cached detections) are of the image as annotated.
        if (imageChangedSince(task.frame, task.path)) {
            out.error = QStringLiteral("the image changed since it was annotated; annotate the "
                                       "project again before assist");
            return out;
        }
        QElapsedTimer clock;
        clock.start();
        if (task.cached) {
            out.detections = *task.cached;
        } else {
            out.inferred = true;
            out.detections = infer(task.path, &out.error, &out.note);
            out.inferenceNs = clock.nsecsElapsed();
            if (!out.error.isEmpty())
                return out;
        }
        clock.restart();
        out.proposals =
            proposer->propose(task.frameId, task.path, task.labels, out.detections, options);
        out.verificationNs = clock.nsecsElapsed();
        out.error = out.proposals.error;
        return out;
    }
};

AssistJob::AssistJob(ProjectStore *store, AssistRequest request, QObject *parent)
    : Job(tr("Assisting"), parent)
    , m_store(store)
    , m_request(std::move(request))
{
    m_pool.setMaxThreadCount(std::max(1, m_request.jobs));
}

AssistJob::~AssistJob()
{
    for (auto *watcher : m_active) {
        watcher->disconnect(this);
        watcher->cancel();
        watcher->waitForFinished();
    }
    m_pool.waitForDone();
}

QList<Frame> AssistJob::framesFor(const ProjectStore &store, AssistFrames which)
{
    QList<Frame> chosen;
    const QHash<qint64, QList<Label>> labels =
        which == AssistFrames::Unlabelled ? store.labelsByFrame() : QHash<qint64, QList<Label>>();
    for (const Frame &f : store.frames()) {
        if (f.detectState != DetectState::Done || f.reviewState == ReviewState::Excluded ||
            f.reviewState == ReviewState::Negative)
            continue; // ArUco has not spoken yet, or a person said there is nothing to label
        bool wanted = true;
        if (which == AssistFrames::Flagged)
            wanted = f.flags.contains(QLatin1String(flag::NeedsReview));
        else if (which == AssistFrames::Unlabelled)
            wanted = std::none_of(
                labels.value(f.id).cbegin(), labels.value(f.id).cend(), [](const Label &l) {
                    return l.status == LabelStatus::Auto || l.status == LabelStatus::Accepted;
                });
        if (wanted)
            chosen << f;
    }
    return chosen;
}

bool AssistJob::prepare(QString *error)
{
    m_shared = std::make_shared<Shared>();
    Shared &shared = *m_shared;
    shared.modelPath = m_request.model;
    shared.nmsIou = m_request.nmsIou;
    shared.floor = std::min(kInferenceFloor, m_request.confidence);
    std::unique_ptr<OnnxDetector> net = OnnxDetector::load(m_request.model, error);
    if (!net)
        return false;
    const MarkerSet markers = m_store->markerSetOrDefault();
    QString message;
    if (net->names().isEmpty()) { // not an Ultralytics export: the project's own class order
        for (const MarkerClass &c : markers.classes())
            shared.markerOfClass.insert(c.classIndex, c.markerId);
    } else {
        shared.markerOfClass = markers.markerIdsOfClassNames(net->names(), &message);
        if (shared.markerOfClass.isEmpty()) {
            *error = QStringLiteral("%1: refused, %2").arg(m_request.model, message);
            return false;
        }
    }
    shared.idle.push_back(std::move(net));
    DetectorConfig config = m_store->detectorConfig().value_or(DetectorConfig{});
    config.markers = markers;
    shared.proposer = ModelProposer::create(config, error);
    if (!shared.proposer)
        return false;
    QString problem;
    const std::optional<QByteArray> sha = fileSha256(m_request.model, &problem);
    if (!sha) {
        *error = QStringLiteral("cannot read %1: %2").arg(m_request.model, problem);
        return false;
    }
    const QString hash = QString::fromLatin1(*sha);
    m_summary.modelName = QFileInfo(m_request.model).fileName();
    shared.options = {m_request.confidence, m_request.verifiedOnly, m_summary.modelName, hash};
    m_setId = m_store->predictionSet(
        QStringLiteral("assist"),
        QStringLiteral("sha256=%1|floor=%2|nms=%3").arg(hash).arg(shared.floor).arg(shared.nmsIou));
    if (m_setId <= 0) {
        *error = m_store->lastError();
        return false;
    }
    m_frames = framesFor(*m_store, m_request.frames);
    m_summary.frames = int(m_frames.size());
    const QSet<qint64> cached = m_store->framesWithPredictions(m_setId);
    if (!cached.isEmpty())
        m_cached = m_store->predictions(m_setId);
    return true;
}

void AssistJob::run()
{
    QString error;
    if (!prepare(&error))
        return fail(error);
    emit progress(0, int(m_frames.size()));
    if (m_frames.isEmpty())
        return finish();
    for (int i = 0; i < kChunksInFlight; ++i)
        startNextChunk();
}

void AssistJob::onCancel()
{
    for (auto *watcher : m_active)
        watcher->cancel();
}

void AssistJob::startNextChunk()
{
    if (isCancelled() || m_next >= m_frames.size())
        return;
    QList<Task> tasks;
    const qsizetype end = std::min(m_frames.size(), m_next + kChunkSize);
    for (; m_next < end; ++m_next) {
        const Frame &f = m_frames[m_next];
        Task task{f.id, m_store->absolutePath(f.path), m_store->labels(f.id), std::nullopt, f};
        if (const auto it = m_cached.constFind(f.id); it != m_cached.cend())
            task.cached = it.value();
        tasks << task;
    }
    auto *watcher = new QFutureWatcher<Outcome>(this);
    connect(watcher, &QFutureWatcher<Outcome>::resultsReadyAt, this,
            [this, watcher](int begin, int endIndex) { onResults(watcher, begin, endIndex); });
    connect(watcher, &QFutureWatcher<Outcome>::finished, this,
            [this, watcher] { onChunkFinished(watcher); });
    m_active.append(watcher);
    std::shared_ptr<Shared> shared = m_shared;
    watcher->setFuture(QtConcurrent::mapped(&m_pool, std::move(tasks), [shared](const Task &t) {
        try { // an exception leaving a mapped function would drop the rest of the chunk
            return shared->process(t);
        } catch (...) {
            Outcome failed;
            failed.frameId = t.frameId;
            failed.error = QStringLiteral("%1: assist failed with an unexpected error").arg(t.path);
            return failed;
        }
    }));
}

void AssistJob::onResults(QFutureWatcher<Outcome> *watcher, int begin, int end)
{
    if (!m_storeError.isEmpty())
        return;
    QHash<qint64, QList<Detection>> inferred;
    QList<FrameProposals> proposals;
    QList<qint64> saved;
    for (int i = begin; i < end; ++i) {
        const Outcome o = watcher->resultAt(i);
        ++m_done;
        m_summary.inferenceSeconds += o.inferenceNs / 1e9;
        m_summary.verificationSeconds += o.verificationNs / 1e9;
        if (!o.note.isEmpty() && m_summary.notes.size() < AssistSummary::kMaxNotes)
            m_summary.notes << o.note;
        if (!o.error.isEmpty()) {
            ++m_summary.failed;
            const std::optional<Frame> f = m_store->frame(o.frameId);
            emit frameFailed(f ? f->displayName : QString::number(o.frameId), o.error);
            continue;
        }
        (o.inferred ? m_summary.inferred : m_summary.cached) += 1;
        if (o.inferred)
            inferred.insert(o.frameId, o.detections);
        const FrameProposals &p = o.proposals;
        m_summary.suggestions += int(p.suggestions.size());
        m_summary.verified += p.verified;
        m_summary.corrected += p.corrected;
        m_summary.unverified += p.unverified;
        m_summary.seesMarker += p.flags.contains(QLatin1String(flag::ModelSeesMarker)) ? 1 : 0;
        m_summary.disagrees += p.flags.contains(QLatin1String(flag::ModelDisagrees)) ? 1 : 0;
        proposals << p;
        saved << o.frameId;
    }
    // The model's detections first: a run stopped between the two writes infers nothing again.
    if ((!inferred.isEmpty() && !m_store->savePredictions(m_setId, inferred)) ||
        !m_store->saveProposals(proposals)) {
        m_storeError = m_store->lastError();
        cancel();
        return;
    }
    emit framesSaved(saved);
    emit progress(m_done, int(m_frames.size()));
}

void AssistJob::onChunkFinished(QFutureWatcher<Outcome> *watcher)
{
    m_active.removeOne(watcher);
    watcher->deleteLater();
    startNextChunk();
    if (m_active.isEmpty())
        finish();
}

void AssistJob::finish()
{
    m_summary.cancelled = isCancelled();
    if (!m_storeError.isEmpty())
        return fail(m_storeError);
    if (m_summary.frames > 0 && m_summary.failed == m_summary.frames)
        return fail(tr("%1 could not process any of the %2 frames")
                        .arg(m_request.model)
                        .arg(m_summary.frames));
    complete();
}

} // namespace markerlabel
