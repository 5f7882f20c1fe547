#include "clicommon.h"

#include "jobs/assistjob.h"

#include <cstdio>

namespace markerlabel::cli {

namespace {
// The options, as --help lists them.
struct AssistFlags {
    QCommandLineOption project{QStringLiteral("project"), QStringLiteral("Project file."),
                               QStringLiteral("FILE")};
    QCommandLineOption model{
        QStringLiteral("model"),
        QStringLiteral("Ultralytics ONNX export (detect, pose or OBB) trained on marker classes."),
        QStringLiteral("M.onnx")};
    QCommandLineOption frames{
        QStringLiteral("frames"),
        QStringLiteral("flagged (default: frames in the review queue), unlabelled or all."),
        QStringLiteral("WHICH"), QStringLiteral("flagged")};
    QCommandLineOption confidence{QStringLiteral("conf"),
                                  QStringLiteral("Lowest model confidence to propose (default "
                                                 "0.5)."),
                                  QStringLiteral("T"), QStringLiteral("0.5")};
    QCommandLineOption verifiedOnly{
        QStringLiteral("verified-only"),
        QStringLiteral("Propose only what the project's detector reads inside the model's box.")};
    QCommandLineOption jobs{QStringLiteral("jobs"),
                            QStringLiteral("Inference threads, one network each (default 1; "
                                           "OpenCV DNN already uses every core)."),
                            QStringLiteral("N"), QStringLiteral("1")};

    QList<QCommandLineOption> all() const
    {
        return {project, model, frames, confidence, verifiedOnly, jobs};
    }
};

std::optional<AssistRequest> readRequest(const QCommandLineParser &parser, const AssistFlags &f,
                                         QString *problem)
{
    if (!parser.isSet(f.project) || !parser.isSet(f.model)) {
        *problem = QStringLiteral("--project FILE and --model M.onnx are required");
        return std::nullopt;
    }
    AssistRequest request;
    request.model = parser.value(f.model);
    request.verifiedOnly = parser.isSet(f.verifiedOnly);
    const std::optional<AssistFrames> which = fromKeyword<AssistFrames>(parser.value(f.frames));
    if (!which) {
        *problem = QStringLiteral("--frames takes %1").arg(keywordList<AssistFrames>());
        return std::nullopt;
    }
    request.frames = *which;
    bool ok = false;
    request.confidence = parser.value(f.confidence).toDouble(&ok);
    if (!ok || request.confidence <= 0 || request.confidence > 1) {
        *problem = QStringLiteral("--conf takes a confidence above 0 and at most 1");
        return std::nullopt;
    }
    request.jobs = parser.value(f.jobs).toInt(&ok);
    if (!ok || request.jobs < 1 || request.jobs > 64) {
        *problem = QStringLiteral("--jobs takes a number from 1 to 64");
        return std::nullopt;
    }
    return request;
}
} // namespace

int runAssist(const QStringList &args)
{
    const QString cmd = QStringLiteral("assist");
    const AssistFlags flags;
    QCommandLineParser parser;
    for (const QCommandLineOption &o : flags.all())
        parser.addOption(o);
    if (int code = parse(parser, cmd,
                         QStringLiteral("Let a trained model propose labels where ArUco failed; "
                                        "the proposals are suggestions a person accepts or "
                                        "deletes."),
                         args);
        code >= 0)
        return code;
    QString error;
    const std::optional<AssistRequest> request = readRequest(parser, flags, &error);
    if (!request)
        return usageError(cmd, error);
    ProjectStore store;
    if (!store.open(parser.value(flags.project), ProjectStore::OpenMode::OpenExisting, &error)) {
        printErr(QStringLiteral("markerlabel-cli assist: %1").arg(error));
        return kInputsFailed;
    }
    AssistJob job(&store, *request);
    QObject::connect(&job, &AssistJob::frameFailed,
                     [](const QString &name, const QString &message) {
                         printErr(QStringLiteral("%1: %2").arg(name, message));
                     });
    runJob(job, cmd);
    const AssistSummary &s = job.summary();
    if (job.hasFailed() || interrupted.load()) {
        printErr(QStringLiteral("markerlabel-cli assist: %1")
                     .arg(job.hasFailed() ? job.errorString() : QStringLiteral("interrupted")));
        return kInputsFailed;
    }
    std::printf("assisted %d frames with %s (%d inferred, %d from the cache), %d failed\n"
                "suggestions: %d (%d verified, %d with the detector's ID, %d unverified)\n"
                "frames flagged: %d model_sees_marker, %d model_disagrees\n"
                "time: inference %.1f s, verification %.1f s\n",
                s.frames, qPrintable(s.modelName), s.inferred, s.cached, s.failed, s.suggestions,
                s.verified, s.corrected, s.unverified, s.seesMarker, s.disagrees,
                s.inferenceSeconds, s.verificationSeconds);
    for (const QString &note : s.notes)
        printErr(QStringLiteral("markerlabel-cli assist: %1").arg(note));
    return s.failed > 0 ? kInputsFailed : kOk;
}

} // namespace markerlabel::cli
