#include "clicommon.h"

#include "jobs/annotatejob.h"
#include "media/importer.h"

#include <QFileInfo>
#include <QSet>

namespace markerlabel::cli {

int runMerge(const QStringList &args)
{
    const QString cmd = QStringLiteral("merge");
    QCommandLineParser parser;
    parser.addPositionalArgument(
        QStringLiteral("PART"),
        QStringLiteral("Projects to merge, e.g. the shards of a parallel run."),
        QStringLiteral("PART..."));
    const QCommandLineOption project(QStringLiteral("project"),
                                     QStringLiteral("Project to merge into (created if missing)."),
                                     QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Merge projects (the shards of 'annotate --shard i/n') "
                                        "into one, then find sequences "
                                        "and neighbour suggestions across them."),
                         args);
        code >= 0)
        return code;
    if (!parser.isSet(project))
        return usageError(cmd, QStringLiteral("--project FILE is required"));
    if (parser.positionalArguments().isEmpty())
        return usageError(cmd, QStringLiteral("give at least one PART project"));
    ProjectStore store;
    QString error;
    const bool existed = QFileInfo::exists(parser.value(project));
    if (!store.open(parser.value(project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli merge: %1").arg(error));
        return kInputsFailed;
    }
    int failures = 0;
    QSet<int> shardsSeen;
    int shardCount = 0;
    for (const QString &part : parser.positionalArguments()) {
        MergeSummary merged;
        if (!store.mergeFrom(part, &merged, &error)) {
            printErr(QStringLiteral("%1: %2").arg(part, error));
            ++failures;
            continue;
        }
        if (const std::optional<Shard> shard = parseShard(merged.shard, nullptr)) {
            shardsSeen.insert(shard->index);
            shardCount = std::max(shardCount, shard->count);
        }
        printOut(
            QStringLiteral("%1: %2 frames, %3 labels%4")
                .arg(part)
                .arg(merged.frames)
                .arg(merged.labels)
                .arg(merged.duplicates
                         ? QStringLiteral(" (%1 frames were already there)").arg(merged.duplicates)
                         : QString()));
        // A part names the files its frames are: a person sees where they come from.
        for (const QString &source : merged.sourcePaths)
            printOut(QStringLiteral("  from %1").arg(source));
    }
    QStringList missing;
    for (int i = 1; i <= shardCount; ++i)
        if (!shardsSeen.contains(i))
            missing << QStringLiteral("%1/%2").arg(i).arg(shardCount);
    if (!missing.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli merge: shards missing: %1")
                     .arg(missing.join(QStringLiteral(", "))));
        ++failures;
    }
    if (failures == parser.positionalArguments().size()) {
        discardIfEmptyAndNew(store, existed);
        return kInputsFailed;
    }
    // Sequences and suggestions may cross shard boundaries: found once over the whole project.
    const int suggestions = AnnotateJob::linkFrames(&store, &error);
    if (!error.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli merge: cannot write %1: %2")
                     .arg(store.filePath(), error));
        return kInputsFailed;
    }
    printSummary(store);
    printOut(QStringLiteral("suggestions:   %1 from neighbouring frames").arg(suggestions));
    return failures == 0 ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
