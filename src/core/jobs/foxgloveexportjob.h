#pragma once

#include "export/foxgloveexporter.h"
#include "jobs/job.h"

namespace markerlabel {

// The Foxglove export (labels back into the recording) as a job: written on a worker from a
// read-only view of the project, so the window stays responsive; the result is the summary.
class FoxgloveExportJob : public Job
{
    Q_OBJECT
public:
    FoxgloveExportJob(ProjectStore *store, FoxgloveOptions options, QObject *parent = nullptr);
    const FoxgloveSummary &summary() const { return m_summary; }

protected:
    void run() override;

private:
    ProjectStore *m_store;
    FoxgloveOptions m_options;
    FoxgloveSummary m_summary;
};

} // namespace markerlabel
