#include "jobs/job.h"

#include <opencv2/core/utility.hpp>

#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace markerlabel {

namespace {
// Jobs allocate and free a frame's buffers (decoded image, thresholded copies, spectra) once per
// frame on each worker. By default glibc gives blocks that large back to the kernel at once (its
// own mapping, or a trim of the thread's heap), so the next frame faults every page in again: a
// quarter of a fresh CLI's annotate time went there. Kept in the process, they are reused.
void keepFrameBuffersInProcess()
{
    static std::once_flag once;
    std::call_once(once, [] {
#if defined(__GLIBC__)
        mallopt(M_MMAP_THRESHOLD, 16 << 20); // blocks up to 16 MB (4K grey: 8 MB) from the heap
        mallopt(M_TRIM_THRESHOLD, 64 << 20); // and up to 64 MB free per heap kept for the next
#endif
    });
}
} // namespace

namespace {
std::mutex g_openCvThreadsMutex;
int g_serialHolders = 0;
int g_openCvThreadsBefore = 0;
} // namespace

SerialOpenCvLoops::SerialOpenCvLoops()
{
    const std::lock_guard lock(g_openCvThreadsMutex);
    if (g_serialHolders++ == 0) {
        g_openCvThreadsBefore = cv::getNumThreads();
        cv::setNumThreads(1);
    }
}

SerialOpenCvLoops::~SerialOpenCvLoops()
{
    const std::lock_guard lock(g_openCvThreadsMutex);
    if (--g_serialHolders == 0)
        cv::setNumThreads(g_openCvThreadsBefore);
}

JobContext::JobContext(std::shared_ptr<std::atomic<bool>> cancelled, QPointer<Job> job)
    : m_cancelled(std::move(cancelled))
    , m_job(std::move(job))
{}

bool JobContext::report(int done, int total) const
{
    QPointer<Job> job = m_job;
    if (job)
        QMetaObject::invokeMethod(
            job.data(),
            [job, done, total] {
                if (job)
                    emit job->progress(done, total);
            },
            Qt::QueuedConnection);
    return !m_cancelled->load();
}

Job::Job(QString title, QObject *parent)
    : QObject(parent)
    , m_title(std::move(title))
{
    keepFrameBuffersInProcess();
}

Job::~Job()
{
    // The worker holds only values, but it must not outlive what it reports to.
    m_cancelled->store(true);
    m_worker.waitForFinished();
}

void Job::start()
{
    if (m_running)
        return;
    m_running = true;
    m_error.clear();
    run();
}

void Job::cancel()
{
    if (!m_running || m_cancelled->exchange(true))
        return;
    onCancel();
}

void Job::setTitle(const QString &title)
{
    if (title == m_title)
        return;
    m_title = title;
    emit titleChanged(title);
}

void Job::complete()
{
    m_running = false;
    emit finished();
}

void Job::fail(const QString &error)
{
    m_error = error.isEmpty() ? QStringLiteral("failed") : error;
    complete();
}

} // namespace markerlabel
