#include "jobs/annotatejob.h"

#include "files/contenthash.h"
#include "files/regularfile.h"
#include "review/neighboursuggester.h"
#include "review/sequencebuilder.h"

#include <QtConcurrent/QtConcurrentMap>

namespace markerlabel {

namespace {
// Small chunks keep memory flat for 100k frames; two in flight keep every thread busy.
constexpr qsizetype kChunkSize = 32;
constexpr int kChunksInFlight = 2;
// Results are written in batches of this many frames (one transaction each, a sixteenth of the
// main thread's commits), or after this long, and whenever a chunk ends; a crash loses at most
// these to --resume. The time keeps progress moving where frames are slow (large images).
constexpr qsizetype kSaveBatch = 16;
constexpr qint64 kSaveAfterMs = 250;
} // namespace

AnnotateJob::AnnotateJob(ProjectStore *store, std::shared_ptr<const FrameDetector> detector,
                         QList<Frame> frames, int threads, QObject *parent, QList<Frame> recheck)
    : Job(tr("Annotating"), parent)
    , m_store(store)
    , m_detector(std::move(detector))
    , m_frames(std::move(frames))
    , m_firstRecheck(m_frames.size())
{
    m_frames += recheck;
    m_pool.setMaxThreadCount(std::max(1, threads));
    for (const Frame &f : m_frames)
        m_names.insert(f.id, f.displayName);
}

AnnotateJob::~AnnotateJob()
{
    for (auto *watcher : m_active) {
        watcher->disconnect(this);
        watcher->cancel();
        watcher->waitForFinished();
    }
    m_pool.waitForDone();
}

void AnnotateJob::run()
{
    emit progress(0, int(m_frames.size()));
    if (m_frames.isEmpty()) {
        finish();
        return;
    }
    if (m_pool.maxThreadCount() >= 2)
        m_serialOpenCv.emplace();
    m_sinceSave.start();
    for (int i = 0; i < kChunksInFlight; ++i)
        startNextChunk();
}

void AnnotateJob::onCancel()
{
    for (auto *watcher : m_active)
        watcher->cancel();
}

void AnnotateJob::startNextChunk()
{
    if (isCancelled() || m_next >= m_frames.size())
        return;
    QList<Task> tasks;
    const qsizetype end = std::min(m_frames.size(), m_next + kChunkSize);
    for (; m_next < end; ++m_next) {
        const Frame &f = m_frames[m_next];
        tasks.append({f.id, m_store->absolutePath(f.path),
                      m_next >= m_firstRecheck ? std::optional(f.file) : std::nullopt});
    }
    auto *watcher = new QFutureWatcher<FrameDetection>(this);
    connect(watcher, &QFutureWatcher<FrameDetection>::resultsReadyAt, this,
            [this, watcher](int begin, int endIndex) { onResults(watcher, begin, endIndex); });
    connect(watcher, &QFutureWatcher<FrameDetection>::finished, this,
            [this, watcher] { onChunkFinished(watcher); });
    m_active.append(watcher);
    std::shared_ptr<const FrameDetector> detector = m_detector;
    watcher->setFuture(
        QtConcurrent::mapped(&m_pool, std::move(tasks), [detector](const Task &task) {
            // An exception leaving a mapped function would drop the rest of the chunk unreported.
            try {
                return detectTask(*detector, task);
            } catch (...) {
                FrameDetection failed;
                failed.frameId = task.id;
                failed.error = QStringLiteral("detection failed with an unexpected error");
                return failed;
            }
        }));
}

FrameDetection AnnotateJob::detectTask(const FrameDetector &detector, const Task &task)
{
    if (!task.recheck)
        return detector.detectFile(task.id, task.path);
    FrameDetection result;
    result.frameId = task.id;
    result.ok = true;
    const FileIdentity &then = *task.recheck;
    const std::optional<FileIdentity> now = statIdentity(task.path);
    // A file that is gone stays as it was: the export names it, and nothing a person did is lost.
    result.recheck = ImageRecheck::Unchanged;
    if (!now)
        return result;
    // Size and time alone do not tell (cp -p, rsync -a and tar keep the time): the content does.
    QString ignored;
    const std::optional<QByteArray> hash = fileContentHash(task.path, &ignored);
    if (!hash)
        return result;
    if (*hash == then.hash) {
        if (now->size == then.size && now->mtimeNs == then.mtimeNs)
            return result;
        result.recheck = ImageRecheck::SameBytes;
        result.file = {now->size, now->mtimeNs, *hash};
        return result;
    }
    result = detector.detectFile(task.id, task.path);
    result.recheck = ImageRecheck::Changed;
    if (result.ok)
        for (const char *f : {flag::ImageChanged, flag::NeedsReview})
            if (!result.flags.contains(QLatin1String(f)))
                result.flags << QString::fromLatin1(f);
    return result;
}

void AnnotateJob::onResults(QFutureWatcher<FrameDetection> *watcher, int begin, int end)
{
    if (!m_summary.storeError.isEmpty())
        return;
    for (int i = begin; i < end; ++i)
        m_unsaved.append(watcher->resultAt(i));
    if (m_unsaved.size() >= kSaveBatch || m_sinceSave.elapsed() >= kSaveAfterMs)
        saveUnsaved();
}

void AnnotateJob::saveUnsaved()
{
    if (m_unsaved.isEmpty() || !m_summary.storeError.isEmpty())
        return;
    const QList<FrameDetection> batch = std::exchange(m_unsaved, {});
    m_sinceSave.restart();
    if (!m_store->saveDetections(batch)) {
        m_summary.storeError = m_store->lastError();
        cancel();
        return;
    }
    QList<qint64> saved;
    for (const FrameDetection &d : batch) {
        ++m_done;
        if (d.recheck == ImageRecheck::Unchanged || d.recheck == ImageRecheck::SameBytes)
            continue;
        saved.append(d.frameId);
        m_summary.changedImages += d.recheck == ImageRecheck::Changed ? 1 : 0;
        if (d.ok) {
            ++m_summary.processed;
            m_summary.labels += int(d.labels.size());
            m_summary.needsReview += d.flags.contains(QLatin1String(flag::NeedsReview)) ? 1 : 0;
        } else {
            ++m_summary.failed;
            emit frameFailed(m_names.value(d.frameId), d.error);
        }
    }
    emit framesSaved(saved);
    emit progress(m_done, int(m_frames.size()));
}

void AnnotateJob::onChunkFinished(QFutureWatcher<FrameDetection> *watcher)
{
    m_active.removeOne(watcher);
    watcher->deleteLater();
    saveUnsaved();
    startNextChunk();
    if (m_active.isEmpty())
        finish();
}

int AnnotateJob::linkFrames(ProjectStore *store, QString *error)
{
    if (!store->setSequences(SequenceBuilder::build(store->signatures()))) {
        *error = store->lastError();
        return 0;
    }
    return NeighbourSuggester::run(store, error).suggestions;
}

void AnnotateJob::finish()
{
    saveUnsaved();
    m_serialOpenCv.reset();
    m_summary.cancelled = isCancelled();
    if (!m_summary.cancelled && m_summary.storeError.isEmpty())
        m_summary.suggestions = linkFrames(m_store, &m_summary.storeError);
    if (m_summary.storeError.isEmpty())
        complete();
    else
        fail(m_summary.storeError);
}

} // namespace markerlabel
