#include "jobs/exportjob.h"

namespace markerlabel {

ExportJob::ExportJob(ProjectStore *store, ExportOptions options, QObject *parent)
    : Job(tr("Exporting"), parent)
    , m_store(store)
    , m_options(std::move(options))
{}

ExportPlan ExportJob::planOf(const QString &projectFile, const ExportOptions &options)
{
    ProjectStore view;
    if (!view.open(projectFile, ProjectStore::OpenMode::ReadOnly, nullptr))
        return {};
    return DatasetExporter(&view, options).plan();
}

void ExportJob::run()
{
    struct Written {
        ExportOutcome outcome;
        QString error;
    };
    const QString project = m_store->filePath();
    const ExportOptions options = m_options;
    runOnWorker<Written>(
        [project, options](const JobContext &context) {
            Written w;
            w.outcome.plan = planOf(project, options);
            const bool ok = DatasetExporter::write(
                options, w.outcome.plan, &w.outcome.summary, &w.error,
                [&context](int done, int total) { return context.report(done, total); });
            w.outcome.written = ok && !w.outcome.summary.cancelled;
            return w;
        },
        [this](Written w) {
            m_outcome = std::move(w.outcome);
            // Remembered even when validation failed or the run was cancelled: the files are there.
            if (!m_outcome.summary.newSplits.isEmpty() &&
                !m_store->setSplits(m_outcome.summary.newSplits))
                return fail(tr("dataset written, but the splits could not be stored in %1: %2")
                                .arg(m_store->filePath(), m_store->lastError()));
            if (!m_outcome.written)
                return fail(w.error); // "export cancelled; …" when it was

            complete();
        });
}

} // namespace markerlabel
