#include "jobs/job.h"

namespace markerlabel {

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
{}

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
