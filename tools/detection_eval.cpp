// Developer tool: detection recall and wrong labels against ground truth, per condition, for
// each detector setting — the numbers behind the README's detection table.
//
//   detection_eval [--passes default,robust] [--verbose] DIR...
//
// DIR holds a ground_truth.json, either the demo generator's (conditions sharp / motion /
// defocus / negative) or ../shared/realdata's (per file: dictionary and markers; condition
// "real"). A found marker is an automatic label with the right ID and IoU >= 0.5; a wrong one is
// an automatic label matching no marker. Suggestions are counted apart, right and wrong.

#include "demo/demogenerator.h"
#include "detection/framedetector.h"
#include "evaluation/matching.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMap>
#include <QtConcurrent>

#include "media/blur.h"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>

using namespace markerlabel;

namespace {
struct TruthMarker {
    int id = 0;
    QRectF box;
    bool counted = true;    // false: outside the marker set, cut by the border or occluded: neither
                            // found nor missed
    bool hasBox = true;     // false: ground truth names the ID only
    bool wantsLook = false; // a whitelisted marker cut by the border or occluded: its frame should
                            // be flagged unless labelled
    QString kind;           // "cut" or "occluded" for those
};

struct TruthFrame {
    QString path;
    QString condition;
    QString dictionary;
    QList<TruthMarker> markers;
};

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

QList<TruthFrame> readTruth(const QString &dir, QString *error)
{
    QFile file(QDir(dir).filePath(QStringLiteral("ground_truth.json")));
    if (!file.open(QIODevice::ReadOnly)) {
        *error = QStringLiteral("cannot read %1").arg(file.fileName());
        return {};
    }
    const QJsonObject root = QJsonDocument::fromJson(file.readAll()).object();
    QList<TruthFrame> frames;
    if (root.contains(QLatin1String("frames"))) { // the demo generator's
        const QList<DemoFrame> demo = DemoGenerator::readGroundTruth(dir, error);
        for (const DemoFrame &f : demo) {
            TruthFrame t{QDir(dir).filePath(f.file), f.condition, QStringLiteral("rcll"), {}};
            for (const DemoMarker &m : f.markers)
                t.markers.append({m.id, boundingBox(m.corners),
                                  m.whitelisted && !m.cut && !m.occluded, true,
                                  m.whitelisted && (m.cut || m.occluded),
                                  m.cut        ? QStringLiteral("cut")
                                  : m.occluded ? QStringLiteral("occluded")
                                               : QString()});
            frames.append(t);
        }
        return frames;
    }
    for (auto it = root.begin(); it != root.end(); ++it) { // ../shared/realdata's
        const QJsonObject o = it.value().toObject();
        if (!o.value(QLatin1String("markers")).isArray() ||
            !QFile::exists(QDir(dir).filePath(it.key())))
            continue;
        if (!isKnownDictionary(o.value(QLatin1String("dictionary")).toString())) {
            std::fprintf(stderr, "skipped %s: dictionary %s is not one of OpenCV's\n",
                         qPrintable(it.key()),
                         qPrintable(o.value(QLatin1String("dictionary")).toString()));
            continue;
        }
        TruthFrame t{QDir(dir).filePath(it.key()),
                     QStringLiteral("real"),
                     o.value(QLatin1String("dictionary")).toString(),
                     {}};
        for (const QJsonValue &v : o.value(QLatin1String("markers")).toArray()) {
            Corners c;
            const QJsonArray corners = v.toObject().value(QLatin1String("corners")).toArray();
            for (int i = 0; i < 4 && i < corners.size(); ++i)
                c[i] =
                    QPointF(corners[i].toArray()[0].toDouble(), corners[i].toArray()[1].toDouble());
            t.markers.append({v.toObject().value(QLatin1String("id")).toInt(),
                              boundingBox(c),
                              true,
                              corners.size() == 4,
                              false,
                              {}});
        }
        frames.append(t);
    }
    return frames;
}

// Blur ladders over real photographs: each photo motion-blurred 0..30 px at three angles and
// defocused at radius 2..8, written losslessly to `dir`. Ground truth: the photo's own where it
// has one, else what OpenCV's defaults read on the sharp photo.
QList<TruthFrame> blurLadders(const QList<TruthFrame> &real, const QString &dir)
{
    QList<TruthFrame> ladder;
    for (const TruthFrame &photo : real) {
        cv::Mat image = cv::imread(photo.path.toStdString(), cv::IMREAD_COLOR);
        if (image.empty())
            continue;
        TruthFrame truth = photo;
        if (truth.markers.isEmpty()) { // no ground truth: the sharp photo's plain reads
            DetectorConfig config;
            config.markers = MarkerSet::fromIds(photo.dictionary, allMarkerIds(photo.dictionary));
            config.passes = QStringLiteral("default");
            QString error;
            const auto detector = FrameDetector::create(config, &error);
            for (const Label &l : detector->detectFile(0, photo.path).labels)
                truth.markers.append({l.markerId, l.box, true, true, false, {}});
            if (truth.markers.isEmpty())
                continue;
        }
        auto add = [&](const QString &condition, const QString &suffix, const cv::Mat &blurred) {
            TruthFrame f = truth;
            f.condition = condition;
            f.path = QDir(dir).filePath(QFileInfo(photo.path).completeBaseName() + suffix +
                                        QStringLiteral(".png"));
            cv::imwrite(f.path.toStdString(), blurred);
            ladder.append(f);
        };
        for (int angle : {0, 60, 120})
            for (int length : {6, 12, 18, 24, 30}) {
                cv::Mat b = image.clone();
                blur::motion(b, length, angle);
                add(QStringLiteral("ladder_motion"),
                    QStringLiteral("_m%1_%2").arg(length).arg(angle), b);
            }
        for (int radius : {2, 4, 6, 8}) {
            cv::Mat b = image.clone();
            blur::defocus(b, radius);
            add(QStringLiteral("ladder_defocus"), QStringLiteral("_d%1").arg(radius), b);
        }
    }
    return ladder;
}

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
QMap<QString, std::shared_ptr<FrameDetector>> detectorsFor(const QList<TruthFrame> &frames,
                                                           const QString &passes)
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
    for (const Label &l : d.labels) {
        const auto match = std::find_if(f.markers.cbegin(), f.markers.cend(),
                                        [&](const TruthMarker &m) { return matches(l, m); });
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

void printTable(const QString &passes, const QMap<QString, Tally> &tallies)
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
        print(qPrintable(it.key()), t, byPass.join(u' '));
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

// The frames of every folder given (a real photo in two folders counts once), and the blur
// ladders when asked for; empty when a folder cannot be read (said on stderr).
std::optional<QList<TruthFrame>> readInputs(const QCommandLineParser &parser)
{
    QList<TruthFrame> frames;
    for (const QString &dir : parser.positionalArguments()) {
        QString error;
        const QList<TruthFrame> read = readTruth(dir, &error);
        if (read.isEmpty()) {
            std::fprintf(stderr, "%s: %s\n", qPrintable(dir),
                         qPrintable(error.isEmpty() ? QStringLiteral("no frames") : error));
            return std::nullopt;
        }
        for (const TruthFrame &f : read) // the same photo in two folders counts once
            if (f.condition != QLatin1String("real") ||
                std::none_of(frames.cbegin(), frames.cend(), [&](const TruthFrame &g) {
                    return QFileInfo(g.path).fileName() == QFileInfo(f.path).fileName();
                }))
                frames.append(f);
    }
    if (parser.isSet(QStringLiteral("ladders"))) {
        QList<TruthFrame> real;
        for (const TruthFrame &f : frames)
            if (f.condition == QLatin1String("real"))
                real.append(f);
        QDir().mkpath(parser.value(QStringLiteral("ladders")));
        frames << blurLadders(real, parser.value(QStringLiteral("ladders")));
    }
    return frames;
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QCommandLineParser parser;
    parser.addHelpOption();
    parser.addOption({QStringLiteral("passes"),
                      QStringLiteral("Comma-separated detector settings."), QStringLiteral("LIST"),
                      QStringLiteral("default,robust")});
    parser.addOption({QStringLiteral("verbose"), QStringLiteral("One line per frame.")});
    parser.addOption({QStringLiteral("ladders"),
                      QStringLiteral("Add blur ladders of the real photos, written to DIR."),
                      QStringLiteral("DIR")});
    parser.addPositionalArgument(QStringLiteral("DIR"),
                                 QStringLiteral("Folders with a ground_truth.json."));
    parser.process(app);
    const std::optional<QList<TruthFrame>> frames = readInputs(parser);
    if (!frames)
        return 1;
    if (frames->isEmpty())
        parser.showHelp(2);
    for (const QString &passes : parser.value(QStringLiteral("passes")).split(u',')) {
        const QMap<QString, std::shared_ptr<FrameDetector>> detectors =
            detectorsFor(*frames, passes);
        if (detectors.isEmpty())
            return 1;
        QList<FrameDetection> detections;
        if (qEnvironmentVariableIsSet("ML_DEBUG_CAND")) { // one by one, with the frame's index
            for (qsizetype i = 0; i < frames->size(); ++i) {
                std::printf("FRAME %lld %s\n", qint64(i), qPrintable((*frames)[i].path));
                std::fflush(stdout);
                detections.append(
                    detectors.value(setOf((*frames)[i]))->detectFile(i, (*frames)[i].path));
            }
        } else {
            detections = QtConcurrent::blockingMapped(*frames, [&](const TruthFrame &f) {
                return detectors.value(setOf(f))->detectFile(0, f.path);
            });
        }
        QMap<QString, Tally> tallies;
        for (qsizetype i = 0; i < frames->size(); ++i)
            scoreFrame((*frames)[i], detections[i], tallies[(*frames)[i].condition],
                       parser.isSet(QStringLiteral("verbose")));
        printTable(passes, tallies);
    }
    return 0;
}
