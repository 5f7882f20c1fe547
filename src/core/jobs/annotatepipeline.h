#pragma once

#include "jobs/annotatejob.h"
#include "jobs/importjob.h"

namespace markerlabel {

struct AnnotatePipelineOptions {
    QStringList inputs;   // folders, images, videos to import first; none: annotate what is there
    ImportOptions import; // folder options default to the store's
    bool includeAnnotated =
        false; // detect again on frames annotated before (the CLI without --resume)
    int threads = 1;
};

// The path every frame takes into a project: import → detect → sequences → suggestions.
// The CLI's annotate, the window's open/drop and (for the last two steps, through
// AnnotateJob::linkFrames) merge all run it. One job: its title says the step.
class AnnotatePipeline : public Job
{
    Q_OBJECT
public:
    AnnotatePipeline(ProjectStore *store, std::shared_ptr<const FrameDetector> detector,
                     AnnotatePipelineOptions options, QObject *parent = nullptr);
    ~AnnotatePipeline() override;

    const ImportOutcome &imported() const; // empty when nothing was imported
    const AnnotateSummary &summary() const;
    bool detectionStarted() const { return m_annotate != nullptr; } // past the import step

signals:
    void framesImported(int added); // the new frames are in the store, detection starts next
    void framesSaved(const QList<qint64> &frameIds);
    void frameFailed(const QString &displayName, const QString &message);

protected:
    void run() override;
    void onCancel() override;

private:
    void annotate();
    void follow(Job *step);

    ProjectStore *m_store;
    std::shared_ptr<const FrameDetector> m_detector;
    AnnotatePipelineOptions m_options;
    std::unique_ptr<ImportJob> m_import;
    std::unique_ptr<AnnotateJob> m_annotate;
    Job *m_step = nullptr;
};

} // namespace markerlabel
