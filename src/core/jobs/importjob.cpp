#include "jobs/importjob.h"

#include "media/duplicatefinder.h"

namespace markerlabel {

ImportJob::ImportJob(ProjectStore *store, QStringList inputs, ImportOptions options,
                     QObject *parent)
    : Job(tr("Importing"), parent)
    , m_store(store)
    , m_inputs(std::move(inputs))
    , m_options(std::move(options))
{}

void ImportJob::run()
{
    ImportOptions options = m_options;
    if (options.framesDir.isEmpty())
        options.framesDir = m_store->framesDir();
    if (options.skipDir.isEmpty())
        options.skipDir = m_store->framesDir();
    if (options.knownSources.isEmpty())
        options.knownSources = m_store->sources();
    QList<KnownFrame> existing; // for the duplicate check on the worker
    for (const Frame &f : m_store->frames())
        existing.append({m_store->absolutePath(f.path), f.bag});
    const QStringList inputs = m_inputs;
    runOnWorker<ImportResult>(
        [options, inputs, existing](const JobContext &context) {
            ImportResult result =
                Importer(options).collect(inputs, [&context](int done, int total, const QString &) {
                    return context.report(done, total);
                });
            result.frames =
                DuplicateFinder::withoutDuplicates(existing, result.frames, &result.notes);
            return result;
        },
        [this](ImportResult result) {
            m_outcome.result = std::move(result);
            // Sources first: no frame is ever stored without the source it lies in.
            if (!m_store->addSources(m_outcome.result.sources))
                return fail(tr("cannot record the inputs in %1: %2")
                                .arg(m_store->filePath(), m_store->lastError()));
            m_outcome.added = m_store->addFrames(m_outcome.result.frames, &m_outcome.storeError);
            if (m_outcome.added == 0 && !m_outcome.result.frames.isEmpty() &&
                !m_outcome.storeError.isEmpty())
                fail(tr("cannot add frames to %1: %2")
                         .arg(m_store->filePath(), m_outcome.storeError));
            else
                complete();
        });
}

} // namespace markerlabel
