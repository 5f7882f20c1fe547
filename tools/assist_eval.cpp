// What model assist yields on frames with ground truth (developer tool, not installed): runs
// `AssistJob` on an annotated project and scores its suggestions against the demo generator's
// ground_truth.json of each folder the frames came from.
//
//   assist_eval --project P.mlproj --model M.onnx [--thresholds 0.3,0.5,0.7] DEMO_DIR...
//
// Per threshold: of the markers ArUco missed (no automatic label with their ID at IoU >= 0.5),
// how many got a suggestion with the right ID; and how many verified, corrected and unverified
// suggestions carry the right ID (precision). Cut and occluded markers count for precision only.
#include "demo/demogenerator.h"
#include "jobs/assistjob.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QSignalSpy>

#include <cstdio>

using namespace markerlabel;

namespace {
struct Truth {
    int id = 0;
    QRectF box;
    bool scored = true; // false for cut and occluded markers: a right suggestion on one is right,
                        // a missing one is not missed
};

constexpr double kMatchIou = 0.5;

QHash<QString, QList<Truth>> readTruth(const QStringList &dirs, QString *error)
{
    QHash<QString, QList<Truth>> byPath;
    for (const QString &dir : dirs) {
        const QList<DemoFrame> frames = DemoGenerator::readGroundTruth(dir, error);
        if (!error->isEmpty())
            return {};
        for (const DemoFrame &f : frames) {
            QList<Truth> &markers =
                byPath[QFileInfo(QDir(dir).filePath(f.file)).absoluteFilePath()];
            for (const DemoMarker &m : f.markers)
                if (m.whitelisted)
                    markers.append({m.id, boundingBox(m.corners), !m.cut && !m.occluded});
        }
    }
    return byPath;
}

bool matches(const Label &l, const Truth &t)
{
    return l.markerId == t.id && iou(boundingBox(l.corners), t.box) >= kMatchIou;
}

struct Tally {
    int missed = 0;                            // markers ArUco missed
    int missedProposed = 0;                    // of those, with a right suggestion
    QMap<ModelCheck, QPair<int, int>> byCheck; // right, all
};

Tally score(const ProjectStore &store, const QHash<QString, QList<Truth>> &truth, double threshold)
{
    Tally t;
    const QHash<qint64, QList<Label>> labels = store.labelsByFrame();
    for (const Frame &f : store.frames()) {
        const QList<Truth> markers = truth.value(store.absolutePath(f.path));
        const QList<Label> frameLabels = labels.value(f.id);
        QList<Label> proposals;
        for (const Label &l : frameLabels)
            if (l.source == LabelSource::Model && l.confidence >= threshold)
                proposals << l;
        for (const Truth &m : markers) {
            if (!m.scored)
                continue;
            const bool byAruco =
                std::any_of(frameLabels.cbegin(), frameLabels.cend(), [&](const Label &l) {
                    return l.source == LabelSource::Aruco && l.status == LabelStatus::Auto &&
                           matches(l, m);
                });
            if (byAruco)
                continue;
            ++t.missed;
            t.missedProposed += std::any_of(proposals.cbegin(), proposals.cend(),
                                            [&](const Label &l) { return matches(l, m); })
                                    ? 1
                                    : 0;
        }
        for (const Label &l : proposals) {
            const bool right = std::any_of(markers.cbegin(), markers.cend(),
                                           [&](const Truth &m) { return matches(l, m); });
            t.byCheck[l.check].first += right ? 1 : 0;
            t.byCheck[l.check].second += 1;
        }
    }
    return t;
}

QString ratio(int a, int b)
{
    return b == 0 ? QStringLiteral("%1/%2").arg(a).arg(b)
                  : QStringLiteral("%1/%2 (%3)").arg(a).arg(b).arg(double(a) / b, 0, 'f', 3);
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QCommandLineParser parser;
    parser.addOption(
        {QStringLiteral("project"), QStringLiteral("Annotated project."), QStringLiteral("FILE")});
    parser.addOption({QStringLiteral("model"), QStringLiteral("ONNX model."), QStringLiteral("M")});
    parser.addOption({QStringLiteral("thresholds"), QStringLiteral("Comma-separated."),
                      QStringLiteral("LIST"), QStringLiteral("0.3,0.5,0.7")});
    parser.addPositionalArgument(QStringLiteral("DEMO_DIR"),
                                 QStringLiteral("Folders with ground_truth.json."));
    parser.addHelpOption();
    parser.process(app);
    QList<double> thresholds;
    for (const QString &v : parser.value(QStringLiteral("thresholds")).split(u','))
        thresholds << v.toDouble();
    std::sort(thresholds.begin(), thresholds.end());
    QString error;
    const QHash<QString, QList<Truth>> truth = readTruth(parser.positionalArguments(), &error);
    ProjectStore store;
    if (!error.isEmpty() || thresholds.isEmpty() ||
        !store.open(parser.value(QStringLiteral("project")), ProjectStore::OpenMode::OpenExisting,
                    &error)) {
        std::fprintf(stderr, "assist_eval: %s\n", qPrintable(error));
        return 1;
    }
    AssistRequest request;
    request.model = parser.value(QStringLiteral("model"));
    request.frames = AssistFrames::All;
    request.confidence = thresholds.first();
    AssistJob job(&store, request);
    QSignalSpy finished(&job, &Job::finished);
    job.start();
    if (finished.isEmpty() && !finished.wait(24 * 3600 * 1000))
        return 1;
    if (job.hasFailed()) {
        std::fprintf(stderr, "assist_eval: %s\n", qPrintable(job.errorString()));
        return 1;
    }
    const AssistSummary &s = job.summary();
    std::printf("%d frames (%d inferred, %d cached); inference %.1f s, verification %.1f s\n",
                s.frames, s.inferred, s.cached, s.inferenceSeconds, s.verificationSeconds);
    std::printf("| threshold | ArUco missed: right suggestion | verified: right ID | "
                "corrected: right ID | unverified: right ID |\n|---|---|---|---|---|\n");
    for (double threshold : thresholds) {
        const Tally t = score(store, truth, threshold);
        std::printf("| %.2f | %s | %s | %s | %s |\n", threshold,
                    qPrintable(ratio(t.missedProposed, t.missed)),
                    qPrintable(ratio(t.byCheck[ModelCheck::Verified].first,
                                     t.byCheck[ModelCheck::Verified].second)),
                    qPrintable(ratio(t.byCheck[ModelCheck::Corrected].first,
                                     t.byCheck[ModelCheck::Corrected].second)),
                    qPrintable(ratio(t.byCheck[ModelCheck::Unverified].first,
                                     t.byCheck[ModelCheck::Unverified].second)));
    }
    return 0;
}
