#pragma once

#include <QFuture>
#include <QFutureWatcher>
#include <QObject>
#include <QPointer>
#include <QtConcurrent/QtConcurrentRun>

#include <atomic>
#include <functional>
#include <memory>

namespace markerlabel {

class Job;

// Held while a job runs frames in parallel on two or more threads of its own: OpenCV's parallel
// loops inside each frame then only contend with them (bench_annotate, two workers on two cores:
// 6 % more frames per second with one OpenCV thread). The last holder restores OpenCV's setting.
class SerialOpenCvLoops
{
public:
    SerialOpenCvLoops();
    ~SerialOpenCvLoops();
    SerialOpenCvLoops(const SerialOpenCvLoops &) = delete;
    SerialOpenCvLoops &operator=(const SerialOpenCvLoops &) = delete;
};

// What a worker function of a job may touch: its cancel flag and a thread-safe way to report
// progress. It never sees the job's members or the store, only the values it was given.
class JobContext
{
public:
    JobContext(std::shared_ptr<std::atomic<bool>> cancelled, QPointer<Job> job);
    bool isCancelled() const { return m_cancelled->load(); }
    // Queued to the job's thread; returns false once the job is cancelled.
    bool report(int done, int total) const;

private:
    std::shared_ptr<std::atomic<bool>> m_cancelled;
    QPointer<Job> m_job;
};

// The one shape of long work (import, annotate, export, sweep, and the next ones): values in
// through the constructor, start() returns at once, progress(done, total) while it runs,
// cancel() at any time, finished() once, then the subclass's result() or errorString().
// A job lives on the thread that owns its store; heavy work runs in runOnWorker(), whose
// function gets only values, and whose result comes back to the job's thread.
class Job : public QObject
{
    Q_OBJECT
public:
    explicit Job(QString title, QObject *parent = nullptr);
    ~Job() override;

    QString title() const { return m_title; } // "Importing", shown beside the progress bar
    void start();
    void cancel();
    bool isRunning() const { return m_running; }
    bool isCancelled() const { return m_cancelled->load(); }
    bool hasFailed() const { return !m_error.isEmpty(); }
    QString errorString() const { return m_error; }

signals:
    void progress(int done, int total);
    void titleChanged(const QString &title);
    void finished();

protected:
    // Begins the work; it ends, now or later, with exactly one complete() or fail().
    virtual void run() = 0;
    virtual void onCancel() {}
    void setTitle(const QString &title);
    void complete();
    void fail(const QString &error);

    // Runs `work` on the global thread pool; `done` gets its value on this job's thread.
    template<typename Result>
    void runOnWorker(std::function<Result(const JobContext &)> work,
                     std::function<void(Result)> done)
    {
        auto *watcher = new QFutureWatcher<Result>(this);
        connect(watcher, &QFutureWatcherBase::finished, this, [this, watcher, done] {
            watcher->deleteLater();
            m_worker = {};
            done(watcher->result());
        });
        const JobContext context(m_cancelled, QPointer<Job>(this));
        QFuture<Result> future = QtConcurrent::run([work, context] { return work(context); });
        m_worker = QFuture<void>(future);
        watcher->setFuture(future);
    }

private:
    QString m_title;
    std::shared_ptr<std::atomic<bool>> m_cancelled = std::make_shared<std::atomic<bool>>(false);
    QFuture<void> m_worker;
    QString m_error;
    bool m_running = false;
};

} // namespace markerlabel
