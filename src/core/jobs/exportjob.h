#pragma once

#include "export/datasetexporter.h"
#include "jobs/job.h"

namespace markerlabel {

struct ExportOutcome {
    ExportPlan plan;
    ExportSummary summary;
    bool written = false; // the dataset is complete and validated
};

// Export: the plan is made from a read-only view of the project and the dataset written on a
// worker; the splits the frames got are then stored on the store's thread.
class ExportJob : public Job
{
    Q_OBJECT
public:
    ExportJob(ProjectStore *store, ExportOptions options, QObject *parent = nullptr);
    const ExportOutcome &outcome() const { return m_outcome; }

    // What an export with these options would write, read from a second, read-only connection
    // to the project file, so it can run on any thread (the dialog's preview).
    static ExportPlan planOf(const QString &projectFile, const ExportOptions &options);

protected:
    void run() override;

private:
    ProjectStore *m_store;
    ExportOptions m_options;
    ExportOutcome m_outcome;
};

} // namespace markerlabel
