#include "jobs/foxgloveexportjob.h"

namespace markerlabel {

FoxgloveExportJob::FoxgloveExportJob(ProjectStore *store, FoxgloveOptions options, QObject *parent)
    : Job(tr("Exporting to Foxglove"), parent)
    , m_store(store)
    , m_options(std::move(options))
{}

void FoxgloveExportJob::run()
{
    struct Written {
        FoxgloveSummary summary;
        QString error;
        bool ok = false;
    };
    const QString project = m_store->filePath();
    const FoxgloveOptions options = m_options;
    runOnWorker<Written>(
        [project, options](const JobContext &context) {
            Written w;
            ProjectStore view;
            if (!view.open(project, ProjectStore::OpenMode::ReadOnly, &w.error))
                return w;
            w.ok = FoxgloveExporter::exportProject(
                view, options, &w.summary, &w.error,
                [&context](int done, int total) { return context.report(done, total); });
            return w;
        },
        [this](Written w) {
            m_summary = std::move(w.summary);
            if (!w.ok)
                return fail(w.error);
            complete();
        });
}

} // namespace markerlabel
