// Developer tool: detection recall and wrong labels against ground truth, per condition, for
// each detector setting — the numbers behind the README's detection table.
//
//   detection_eval [--passes default,robust] [--verbose] [--params FILE] [--off FAMILY,...]
//                  [--ablation] [--totals] [--dump FILE] DIR...
//   detection_eval --params-table
//
// DIR holds a ground_truth.json, either the demo generator's (conditions sharp / motion /
// defocus / negative) or ../shared/realdata's (per file: dictionary and markers; condition
// "real"). A found marker is an automatic label with the right ID and IoU >= 0.5; a wrong one is
// an automatic label matching no marker. Suggestions are counted apart, right and wrong.

#include "detection/framedetector.h"
#include "evaltruth.h"
#include "evaluation/matching.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMap>
#include <QSet>
#include <QTextStream>
#include <QtConcurrent>

#include <cstdio>
#include <numeric>

using namespace markerlabel;
using namespace markerlabel::eval;

namespace {
struct Tally {
    int markers = 0, found = 0, wrong = 0, suggestedRight = 0, suggestedWrong = 0;
    int frames = 0, missedFrames = 0, flagged = 0, flaggedMissed = 0, foreignLabelled = 0;
    int blurredFlag = 0; // frames carrying the informational `blurred` flag
    void add(const Tally &o)
    {
        markers += o.markers, found += o.found, wrong += o.wrong,
            suggestedRight += o.suggestedRight;
        suggestedWrong += o.suggestedWrong, frames += o.frames, missedFrames += o.missedFrames,
            flagged += o.flagged;
        flaggedMissed += o.flaggedMissed, foreignLabelled += o.foreignLabelled,
            blurredFlag += o.blurredFlag;
    }
    QMap<QString, int> byPass; // right automatic labels by the pass that made them
};

bool isBlurredCondition(const QString &c)
{
    return c == QLatin1String("motion") || c == QLatin1String("defocus") ||
           c.startsWith(QLatin1String("ladder_"));
}

// One detector per marker set: the demo's RCLL set, or a real photo's whole dictionary.
QString setOf(const TruthFrame &f)
{
    return f.dictionary == QLatin1String("rcll") ? f.dictionary
                                                 : f.dictionary + QStringLiteral("/all");
}

// Every frame's marker set with `passes`; empty (said on stderr) when one cannot be made.
QMap<QString, std::shared_ptr<FrameDetector>>
detectorsFor(const QList<TruthFrame> &frames, const QString &passes, const DetectionParams &params)
{
    QMap<QString, std::shared_ptr<FrameDetector>> detectors;
    for (const TruthFrame &f : frames) {
        if (detectors.contains(setOf(f)))
            continue;
        DetectorConfig config;
        config.markers = f.dictionary == QLatin1String("rcll")
                             ? *MarkerSet::preset(QStringLiteral("rcll"))
                             : MarkerSet::fromIds(f.dictionary, allMarkerIds(f.dictionary));
        config.passes = passes;
        config.params = params;
        QString error;
        detectors.insert(setOf(f), FrameDetector::create(config, &error));
        if (!detectors.value(setOf(f))) {
            std::fprintf(stderr, "%s\n", qPrintable(error));
            return {};
        }
    }
    return detectors;
}

// One frame's labels and flags against its ground truth, into `t`.
void scoreFrame(const TruthFrame &f, const FrameDetection &d, Tally &t, bool verbose)
{
    QString line;
    for (const TruthMarker &m : f.markers)
        t.markers += m.counted;
    auto matches = [](const Label &l, const TruthMarker &m) {
        return m.id == l.markerId && (!m.hasBox || iou(l.box, m.box) >= 0.5);
    };
    QSet<const TruthMarker *> taken; // a marker is found once: a second label of it is wrong
    for (const Label &l : d.labels) {
        const bool automatic = l.status == LabelStatus::Auto;
        const auto match =
            std::find_if(f.markers.cbegin(), f.markers.cend(), [&](const TruthMarker &m) {
                return matches(l, m) && !(automatic && taken.contains(&m));
            });
        if (automatic && match != f.markers.cend())
            taken.insert(&*match);
        const bool right = match != f.markers.cend();
        const bool foreign =
            std::any_of(f.markers.cbegin(), f.markers.cend(), [&](const TruthMarker &m) {
                return !m.counted && !m.wantsLook && m.hasBox && iou(l.box, m.box) >= 0.5;
            });
        if (l.status == LabelStatus::Auto) {
            if (!right)
                ++t.wrong;
            else if (match->counted)
                ++t.found; // a right read of a cut or occluded marker is neither found nor
                           // wrong
            t.foreignLabelled += !right && foreign;
            if (right)
                ++t.byPass[l.pass];
        } else {
            (right ? t.suggestedRight : t.suggestedWrong)++;
        }
        line += QStringLiteral(" %1%2:%3")
                    .arg(l.status == LabelStatus::Auto ? QString() : QStringLiteral("?"),
                         right ? QStringLiteral("ok") : QStringLiteral("WRONG"), l.pass);
    }
    // A frame with a missed marker: a marker of the set, cut and occluded ones too, with no
    // right automatic label (a suggestion waits for a person: its frame needs review).
    bool missed = false;
    for (const TruthMarker &m : f.markers) {
        if (!m.counted && !m.wantsLook)
            continue;
        const bool labelled = std::any_of(d.labels.cbegin(), d.labels.cend(), [&](const Label &l) {
            return l.status == LabelStatus::Auto &&
                   (m.wantsLook ? iou(l.box, m.box) >= 0.3 : matches(l, m));
        });
        missed |= !labelled;
        if (!labelled)
            line += QStringLiteral(" miss:%1%2:%3px")
                        .arg(m.id)
                        .arg(m.kind.isEmpty() ? QString() : QStringLiteral("(%1)").arg(m.kind))
                        .arg(std::min(m.box.width(), m.box.height()), 0, 'f', 0);
    }
    const bool flagged = d.flags.contains(QLatin1String(flag::NeedsReview));
    ++t.frames;
    t.missedFrames += missed;
    t.flagged += flagged;
    t.flaggedMissed += missed && flagged;
    t.blurredFlag += d.flags.contains(QLatin1String(flag::Blurred));
    if (verbose) {
        QString hints; // where each placed flag points, by the centre of its square
        for (const ReviewHint &h : d.hints) {
            QPointF centre;
            for (const QPointF &p : h.corners)
                centre += p / qreal(h.corners.size());
            hints += QStringLiteral(" %1@%2,%3")
                         .arg(h.reason)
                         .arg(centre.x(), 0, 'f', 0)
                         .arg(centre.y(), 0, 'f', 0);
        }
        std::printf("%-14s %-34s %d markers:%s%s [%s]%s\n", qPrintable(f.condition),
                    qPrintable(f.path.section(u'/', -3)), // set, folder and file
                    int(f.markers.size()), qPrintable(line), missed ? " MISSED" : "",
                    qPrintable(d.flags.join(u',')), qPrintable(hints));
    }
}

void printTable(const QString &passes, const QMap<QString, Tally> &tallies, bool totalsOnly)
{
    std::printf("passes %s\n", qPrintable(passes));
    std::printf("  %-14s %7s %6s %7s %6s %7s %6s %7s  %6s %7s %7s %7s  by pass\n", "condition",
                "markers", "found", "recall", "wrong", "foreign", "sugg.", "s.wrong", "frames",
                "missed", "flagged", "f.miss");
    auto print = [](const char *name, const Tally &t, const QString &byPass) {
        std::printf("  %-14s %7d %6d %7.3f %6d %7d %6d %7d  %6d %7d %7d %7d  %s\n", name, t.markers,
                    t.found, t.markers ? double(t.found) / t.markers : 0.0, t.wrong,
                    t.foreignLabelled, t.suggestedRight, t.suggestedWrong, t.frames, t.missedFrames,
                    t.flagged, t.flaggedMissed, qPrintable(byPass));
    };
    Tally blurred, all;
    for (auto it = tallies.cbegin(); it != tallies.cend(); ++it) {
        const Tally &t = it.value();
        QStringList byPass;
        for (auto p = t.byPass.cbegin(); p != t.byPass.cend(); ++p)
            byPass << QStringLiteral("%1=%2").arg(p.key()).arg(p.value());
        if (!totalsOnly || it.key() == QLatin1String("sharp"))
            print(qPrintable(it.key()), t, totalsOnly ? QString() : byPass.join(u' '));
        if (isBlurredCondition(it.key()) && !it.key().startsWith(QLatin1String("ladder_")))
            blurred.add(t);
        all.add(t);
    }
    if (blurred.markers)
        print("blurred", blurred, {});
    print("all", all, {});
    // Flag recall: flagged frames with a missed marker / frames with a missed marker;
    // precision: flagged frames with a missed marker / flagged frames.
    std::printf(
        "  flags: recall %.3f (%d of %d frames with a missed marker), precision %.3f "
        "(%d flagged), "
        "flagged without a miss %d = %.1f%% of all frames; blurred flag on %d frames\n",
        all.missedFrames ? double(all.flaggedMissed) / all.missedFrames : 1.0, all.flaggedMissed,
        all.missedFrames, all.flagged ? double(all.flaggedMissed) / all.flagged : 1.0, all.flagged,
        all.flagged - all.flaggedMissed,
        all.frames ? 100.0 * (all.flagged - all.flaggedMissed) / all.frames : 0.0, all.blurredFlag);
}

QString cornersText(const Corners &corners)
{
    QStringList points;
    for (const QPointF &p : corners)
        points << QString::asprintf("%.4f,%.4f", p.x(), p.y());
    return points.join(u' ');
}

// One block per frame: everything the detector decided, to the fourth decimal.
bool dumpDetections(const QString &path, const QList<TruthFrame> &frames,
                    const QList<FrameDetection> &detections)
{
    QFile file(path);
    if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
        std::fprintf(stderr, "cannot write %s\n", qPrintable(path));
        return false;
    }
    QTextStream out(&file);
    for (qsizetype i = 0; i < frames.size(); ++i) {
        const FrameDetection &d = detections[i];
        out << frames[i].path << " sharpness " << QString::asprintf("%.4f", d.sharpness)
            << " signature " << d.signature.toHex() << " flags " << d.flags.join(u',')
            << " rejected " << d.rejectedCandidates << " error " << d.error << '\n';
        for (const Label &l : d.labels)
            out << "  label " << l.markerId << ' ' << int(l.status) << ' ' << l.pass << ' '
                << cornersText(l.corners) << '\n';
        for (const ReviewHint &h : d.hints)
            out << "  hint " << h.reason << ' ' << cornersText(h.corners) << '\n';
        for (const IgnoredMarker &m : d.ignored)
            out << "  ignored " << m.markerId << ' ' << cornersText(m.corners) << '\n';
    }
    return true;
}

// The figures a rule is judged by, from one run's tallies.
struct Summary {
    double sharpRecall = 0, blurredRecall = 0, flagRecall = 0, flaggedWithoutMiss = 0;
    int wrong = 0, foreign = 0;
};

Summary summarise(const QMap<QString, Tally> &tallies)
{
    Tally blurred, all;
    for (auto it = tallies.cbegin(); it != tallies.cend(); ++it) {
        if (isBlurredCondition(it.key()) && !it.key().startsWith(QLatin1String("ladder_")))
            blurred.add(it.value());
        all.add(it.value());
    }
    const Tally sharp = tallies.value(QStringLiteral("sharp"));
    const auto share = [](int part, int whole) { return whole ? double(part) / whole : 1.0; };
    return {share(sharp.found, sharp.markers),
            share(blurred.found, blurred.markers),
            share(all.flaggedMissed, all.missedFrames),
            share(all.flagged - all.flaggedMissed, all.frames),
            all.wrong,
            all.foreignLabelled};
}

// Every frame through the detectors, scored; `times` gets the stages' times where given.
std::optional<QMap<QString, Tally>> evaluate(const QList<TruthFrame> &frames, const QString &passes,
                                             const DetectionParams &params,
                                             const QCommandLineParser &parser,
                                             StageTimes *times = nullptr, bool reported = true)
{
    const QMap<QString, std::shared_ptr<FrameDetector>> detectors =
        detectorsFor(frames, passes, params);
    if (detectors.isEmpty())
        return std::nullopt;
    QList<FrameDetection> detections(frames.size());
    std::vector<StageTimes> frameTimes(size_t(frames.size()));
    QList<qsizetype> indices(frames.size());
    std::iota(indices.begin(), indices.end(), 0);
    QtConcurrent::blockingMap(indices, [&](qsizetype i) {
        detections[i] =
            detectors.value(setOf(frames[i]))
                ->detectFile(0, frames[i].path, times ? &frameTimes[size_t(i)] : nullptr);
    });
    if (times)
        for (const StageTimes &t : frameTimes)
            times->add(t);
    if (reported && parser.isSet(QStringLiteral("dump")) &&
        !dumpDetections(parser.value(QStringLiteral("dump")) + u'.' + passes, frames, detections))
        return std::nullopt;
    QMap<QString, Tally> tallies;
    for (qsizetype i = 0; i < frames.size(); ++i)
        scoreFrame(frames[i], detections[i], tallies[frames[i].condition],
                   reported && parser.isSet(QStringLiteral("verbose")) &&
                       !parser.isSet(QStringLiteral("totals")));
    return tallies;
}

void printTimes(const StageTimes &times)
{
    qint64 total = 0;
    for (qint64 ns : times.nanoseconds)
        total += ns;
    std::printf("  time per frame by stage (%d frames, one thread's time):", times.frames);
    const QStringList names = StageTimes::names();
    for (int i = 0; i < StageTimes::Count; ++i)
        std::printf(" %s %.2f ms (%.0f%%)", qPrintable(names[i]),
                    1e-6 * double(times.nanoseconds[size_t(i)]) / std::max(1, times.frames),
                    total ? 100.0 * double(times.nanoseconds[size_t(i)]) / double(total) : 0.0);
    std::printf("\n");
}

// The robust passes with each rule family switched off in turn, against all on: a markdown table
// of the changes (docs/detection.md keeps it).
int printAblation(const QList<TruthFrame> &frames, const DetectionParams &params,
                  const QCommandLineParser &parser)
{
    const std::optional<QMap<QString, Tally>> base =
        evaluate(frames, QStringLiteral("robust"), params, parser);
    if (!base)
        return 1;
    const Summary all = summarise(*base);
    std::printf("| rule family switched off | sharp recall | blurred recall | wrong (foreign) | "
                "flag recall | flagged without a miss |\n|---|---|---|---|---|---|\n");
    std::printf("| none (all on) | %.3f | %.3f | %d (%d) | %.3f | %.1f %% |\n", all.sharpRecall,
                all.blurredRecall, all.wrong, all.foreign, all.flagRecall,
                100 * all.flaggedWithoutMiss);
    for (const RuleFamily &family : ruleFamilies()) {
        DetectionParams without = params;
        without.off << QLatin1String(family.name);
        const std::optional<QMap<QString, Tally>> tallies =
            evaluate(frames, QStringLiteral("robust"), without, parser, nullptr, false);
        if (!tallies)
            return 1;
        const Summary s = summarise(*tallies);
        std::printf("| `%s` | %+.3f | %+.3f | %+d (%+d) | %+.3f | %+.1f %% |\n", family.name,
                    s.sharpRecall - all.sharpRecall, s.blurredRecall - all.blurredRecall,
                    s.wrong - all.wrong, s.foreign - all.foreign, s.flagRecall - all.flagRecall,
                    100 * (s.flaggedWithoutMiss - all.flaggedWithoutMiss));
        std::fflush(stdout);
    }
    return 0;
}

// The parameters of --params FILE (defaults without it) less the families of --off.
std::optional<DetectionParams> paramsOf(const QCommandLineParser &parser)
{
    DetectionParams params;
    QString error;
    if (parser.isSet(QStringLiteral("params"))) {
        const std::optional<DetectionParams> read =
            DetectionParams::fromFile(parser.value(QStringLiteral("params")), &error);
        if (!read) {
            std::fprintf(stderr, "%s\n", qPrintable(error));
            return std::nullopt;
        }
        params = *read;
    }
    QJsonObject json = params.toJson();
    QJsonArray off = json.value(QLatin1String("off")).toArray();
    for (const QString &family : parser.values(QStringLiteral("off")))
        for (const QString &name : family.split(u',', Qt::SkipEmptyParts))
            off.append(name);
    json.insert(QStringLiteral("off"), off);
    std::optional<DetectionParams> result = DetectionParams::fromJson(json, &error);
    if (!result)
        std::fprintf(stderr, "--%s\n", qPrintable(error));
    return result;
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QCommandLineParser parser;
    parser.addHelpOption();
    parser.addOptions({
        {QStringLiteral("passes"), QStringLiteral("Comma-separated detector settings."),
         QStringLiteral("LIST"), QStringLiteral("default,robust")},
        {QStringLiteral("verbose"), QStringLiteral("One line per frame, and the stages' times.")},
        {QStringLiteral("totals"),
         QStringLiteral("Totals only: no line per condition or frame (a test range's report).")},
        {QStringLiteral("ladders"),
         QStringLiteral("Add blur ladders of the real photos, written to DIR."),
         QStringLiteral("DIR")},
        {QStringLiteral("dump"),
         QStringLiteral("Write every frame's labels, hints and flags to FILE.PASSES, exactly (to "
                        "compare two builds of the detector)."),
         QStringLiteral("FILE")},
        {QStringLiteral("params"), QStringLiteral("Detector parameters from a JSON file."),
         QStringLiteral("FILE")},
        {QStringLiteral("off"), QStringLiteral("Rule families to switch off, comma-separated."),
         QStringLiteral("LIST")},
        {QStringLiteral("ablation"),
         QStringLiteral("The robust passes with each rule family off in turn: a table.")},
        {QStringLiteral("params-table"),
         QStringLiteral("Print the parameter table (markdown) and the rule families.")},
    });
    parser.addPositionalArgument(QStringLiteral("DIR"),
                                 QStringLiteral("Folders with a ground_truth.json."));
    parser.process(app);
    if (parser.isSet(QStringLiteral("params-table"))) {
        std::printf("| parameter | default | unit | range | why |\n|---|---|---|---|---|\n%s\n\n",
                    qPrintable(DetectionParams::fieldTable().join(u'\n')));
        std::printf("| rule family | what it does |\n|---|---|\n");
        for (const RuleFamily &family : ruleFamilies())
            std::printf("| `%s` | %s |\n", family.name, family.what);
        return 0;
    }
    const std::optional<DetectionParams> params = paramsOf(parser);
    const std::optional<QList<TruthFrame>> frames = readInputs(parser);
    if (!frames || !params)
        return 1;
    if (frames->isEmpty())
        parser.showHelp(2);
    if (parser.isSet(QStringLiteral("ablation")))
        return printAblation(*frames, *params, parser);
    for (const QString &passes : parser.value(QStringLiteral("passes")).split(u',')) {
        StageTimes times;
        const std::optional<QMap<QString, Tally>> tallies =
            evaluate(*frames, passes, *params, parser, &times);
        if (!tallies)
            return 1;
        printTable(passes, *tallies, parser.isSet(QStringLiteral("totals")));
        if (parser.isSet(QStringLiteral("verbose")))
            printTimes(times);
    }
    return 0;
}
