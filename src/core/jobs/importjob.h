#pragma once

#include "jobs/job.h"
#include "media/importer.h"
#include "project/projectstore.h"

namespace markerlabel {

struct ImportOutcome {
    ImportResult result; // frames found, problems per input, notes on what was left out
    int added = 0;       // new frames in the project (duplicates and known paths are not)
    QString storeError;  // adding to the project failed for some frames
};

// Import: inputs (folders, images, videos) are walked, videos extracted and duplicates of the
// project's frames dropped on a worker; the new frames are then added to the store on its thread.
// Empty folder options are taken from the store (its frames folder, its extracted videos).
class ImportJob : public Job
{
    Q_OBJECT
public:
    ImportJob(ProjectStore *store, QStringList inputs, ImportOptions options = {},
              QObject *parent = nullptr);
    const ImportOutcome &outcome() const { return m_outcome; }

protected:
    void run() override;

private:
    ProjectStore *m_store;
    QStringList m_inputs;
    ImportOptions m_options;
    ImportOutcome m_outcome;
};

} // namespace markerlabel
