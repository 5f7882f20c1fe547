#include "jobs/annotatepipeline.h"

namespace markerlabel {

AnnotatePipeline::AnnotatePipeline(ProjectStore *store,
                                   std::shared_ptr<const FrameDetector> detector,
                                   AnnotatePipelineOptions options, QObject *parent)
    : Job(tr("Annotating"), parent)
    , m_store(store)
    , m_detector(std::move(detector))
    , m_options(std::move(options))
{}

AnnotatePipeline::~AnnotatePipeline() = default;

const ImportOutcome &AnnotatePipeline::imported() const
{
    static const ImportOutcome none;
    return m_import ? m_import->outcome() : none;
}

const AnnotateSummary &AnnotatePipeline::summary() const
{
    static const AnnotateSummary none;
    return m_annotate ? m_annotate->summary() : none;
}

void AnnotatePipeline::follow(Job *step)
{
    m_step = step;
    setTitle(step->title());
    connect(step, &Job::progress, this, &Job::progress);
}

void AnnotatePipeline::run()
{
    if (m_options.inputs.isEmpty())
        return annotate();
    m_import = std::make_unique<ImportJob>(m_store, m_options.inputs, m_options.import);
    follow(m_import.get());
    connect(
        m_import.get(), &Job::finished, this,
        [this] {
            if (m_import->hasFailed())
                return fail(m_import->errorString());
            emit framesImported(m_import->outcome().added);
            if (isCancelled())
                return complete();
            annotate();
        },
        Qt::QueuedConnection); // the step's own finished() handlers run first
    m_import->start();
}

void AnnotatePipeline::annotate()
{
    // A full run also looks at the frames people touched: an image changed since goes back to
    // review (its labels were for the old one).
    m_annotate = std::make_unique<AnnotateJob>(
        m_store, m_detector, m_store->framesToAnnotate(m_options.includeAnnotated),
        m_options.threads, nullptr,
        m_options.includeAnnotated ? m_store->framesTouchedByPeople() : QList<Frame>{});
    follow(m_annotate.get());
    connect(m_annotate.get(), &AnnotateJob::framesSaved, this, &AnnotatePipeline::framesSaved);
    connect(m_annotate.get(), &AnnotateJob::frameFailed, this, &AnnotatePipeline::frameFailed);
    connect(
        m_annotate.get(), &Job::finished, this,
        [this] {
            if (m_annotate->hasFailed())
                fail(m_annotate->errorString());
            else
                complete();
        },
        Qt::QueuedConnection);
    m_annotate->start();
}

void AnnotatePipeline::onCancel()
{
    if (m_step)
        m_step->cancel();
}

} // namespace markerlabel
