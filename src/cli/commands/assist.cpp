#include "clicommon.h"
#include "commandline.h"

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

// The request from the command line; the problems are kept in `line`.
AssistRequest readRequest(CommandLine &line, const AssistFlags &f)
{
    line.require({f.project, f.model});
    AssistRequest request;
    request.model = line.value(f.model);
    request.verifiedOnly = line.isSet(f.verifiedOnly);
    request.frames = line.keyword<AssistFrames>(f.frames);
    request.confidence = line.number(f.confidence, 0, 1, false);
    request.jobs = line.integer(f.jobs, 1, 64);
    return request;
}
} // namespace

int runAssist(const QStringList &args)
{
    const AssistFlags flags;
    CommandLine line(QStringLiteral("assist"), flags.all());
    if (int code = line.parse(QStringLiteral("Let a trained model propose labels where ArUco "
                                             "failed; the proposals are suggestions a person "
                                             "accepts or deletes."),
                              args);
        code >= 0)
        return code;
    const AssistRequest request = readRequest(line, flags);
    if (line.hasProblem())
        return line.usageError();
    ProjectStore store;
    if (!line.openProject(flags.project, store))
        return kInputsFailed;
    AssistJob job(&store, request);
    QObject::connect(&job, &AssistJob::frameFailed,
                     [](const QString &name, const QString &message) {
                         printErr(QStringLiteral("%1: %2").arg(name, message));
                     });
    runJob(job, QStringLiteral("assist"));
    const AssistSummary &s = job.summary();
    if (job.hasFailed() || interrupted.load())
        return line.inputsFailed(job.hasFailed() ? job.errorString()
                                                 : QStringLiteral("interrupted"));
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
