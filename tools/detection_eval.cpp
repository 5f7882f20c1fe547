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

#include <cstdio>

using namespace markerlabel;

namespace {
struct TruthMarker {
    int id = 0;
    QRectF box;
    bool counted = true; // false: outside the marker set, neither found nor missed
    bool hasBox = true;  // false: ground truth names the ID only
};

struct TruthFrame {
    QString path;
    QString condition;
    QString dictionary;
    QList<TruthMarker> markers;
};

struct Tally {
    int markers = 0, found = 0, wrong = 0, suggestedRight = 0, suggestedWrong = 0;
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
        const MarkerSet rcll = *MarkerSet::preset(QStringLiteral("rcll"));
        for (const DemoFrame &f : demo) {
            TruthFrame t{QDir(dir).filePath(f.file), f.condition, rcll.dictionary(), {}};
            for (const DemoMarker &m : f.markers)
                t.markers.append({m.id, boundingBox(m.corners), m.whitelisted});
            frames.append(t);
        }
        return frames;
    }
    for (auto it = root.begin(); it != root.end(); ++it) { // ../shared/realdata's
        const QJsonObject o = it.value().toObject();
        if (!o.value(QLatin1String("markers")).isArray() || !QFile::exists(QDir(dir).filePath(it.key())))
            continue;
        if (!isKnownDictionary(o.value(QLatin1String("dictionary")).toString())) {
            std::fprintf(stderr, "skipped %s: dictionary %s is not one of OpenCV's\n", qPrintable(it.key()),
                         qPrintable(o.value(QLatin1String("dictionary")).toString()));
            continue;
        }
        TruthFrame t{QDir(dir).filePath(it.key()), QStringLiteral("real"), o.value(QLatin1String("dictionary")).toString(), {}};
        for (const QJsonValue &v : o.value(QLatin1String("markers")).toArray()) {
            Corners c;
            const QJsonArray corners = v.toObject().value(QLatin1String("corners")).toArray();
            for (int i = 0; i < 4 && i < corners.size(); ++i)
                c[i] = QPointF(corners[i].toArray()[0].toDouble(), corners[i].toArray()[1].toDouble());
            t.markers.append({v.toObject().value(QLatin1String("id")).toInt(), boundingBox(c), true, corners.size() == 4});
        }
        frames.append(t);
    }
    return frames;
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QCommandLineParser parser;
    parser.addHelpOption();
    parser.addOption({QStringLiteral("passes"), QStringLiteral("Comma-separated detector settings."), QStringLiteral("LIST"),
                      QStringLiteral("default,robust")});
    parser.addOption({QStringLiteral("verbose"), QStringLiteral("One line per frame.")});
    parser.addPositionalArgument(QStringLiteral("DIR"), QStringLiteral("Folders with a ground_truth.json."));
    parser.process(app);

    QList<TruthFrame> frames;
    for (const QString &dir : parser.positionalArguments()) {
        QString error;
        const QList<TruthFrame> read = readTruth(dir, &error);
        if (read.isEmpty()) {
            std::fprintf(stderr, "%s: %s\n", qPrintable(dir), qPrintable(error.isEmpty() ? QStringLiteral("no frames") : error));
            return 1;
        }
        for (const TruthFrame &f : read) // the same photo in two folders counts once
            if (f.condition != QLatin1String("real") || std::none_of(frames.cbegin(), frames.cend(),
                             [&](const TruthFrame &g) { return QFileInfo(g.path).fileName() == QFileInfo(f.path).fileName(); }))
                frames.append(f);
    }
    if (frames.isEmpty()) {
        parser.showHelp(2);
    }

    for (const QString &passes : parser.value(QStringLiteral("passes")).split(u',')) {
        QMap<QString, Tally> tallies;
        // One detector per marker set: the demo's RCLL set, or a real photo's whole dictionary.
        auto setOf = [](const TruthFrame &f) { return f.condition == QLatin1String("real") ? f.dictionary : QStringLiteral("rcll"); };
        QMap<QString, std::shared_ptr<FrameDetector>> detectors;
        for (const TruthFrame &f : frames) {
            if (detectors.contains(setOf(f)))
                continue;
            DetectorConfig config;
            config.markers = setOf(f) == QLatin1String("rcll") ? *MarkerSet::preset(QStringLiteral("rcll"))
                                 : MarkerSet::fromIds(f.dictionary, allMarkerIds(f.dictionary));
            config.passes = passes;
            QString error;
            detectors.insert(setOf(f), FrameDetector::create(config, &error));
            if (!detectors.value(setOf(f))) {
                std::fprintf(stderr, "%s\n", qPrintable(error));
                return 1;
            }
        }
        const QList<FrameDetection> detections = QtConcurrent::blockingMapped(frames, [&](const TruthFrame &f) {
            return detectors.value(setOf(f))->detectFile(0, f.path);
        });
        for (qsizetype i = 0; i < frames.size(); ++i) {
            const TruthFrame &f = frames[i];
            Tally &t = tallies[f.condition];
            QString line;
            for (const TruthMarker &m : f.markers)
                t.markers += m.counted;
            for (const Label &l : detections[i].labels) {
                const auto match = std::find_if(f.markers.cbegin(), f.markers.cend(), [&](const TruthMarker &m) {
                    return m.id == l.markerId && (!m.hasBox || iou(l.box, m.box) >= 0.5);
                });
                const bool right = match != f.markers.cend();
                if (l.status == LabelStatus::Auto) {
                    (right ? t.found : t.wrong)++;
                    if (right)
                        ++t.byPass[l.pass];
                } else {
                    (right ? t.suggestedRight : t.suggestedWrong)++;
                }
                line += QStringLiteral(" %1%2:%3").arg(l.status == LabelStatus::Auto ? QString() : QStringLiteral("?"),
                                                        right ? QStringLiteral("ok") : QStringLiteral("WRONG"), l.pass);
            }
            if (parser.isSet(QStringLiteral("verbose")))
                std::printf("%-8s %-40s %d markers:%s\n", qPrintable(f.condition), qPrintable(QFileInfo(f.path).fileName()),
                            int(f.markers.size()), qPrintable(line));
        }
        std::printf("passes %s\n", qPrintable(passes));
        std::printf("  %-9s %7s %6s %7s %6s %10s %10s  by pass\n", "condition", "markers", "found", "recall", "wrong",
                    "suggested", "sugg.wrong");
        Tally blurred;
        for (auto it = tallies.cbegin(); it != tallies.cend(); ++it) {
            const Tally &t = it.value();
            QStringList byPass;
            for (auto p = t.byPass.cbegin(); p != t.byPass.cend(); ++p)
                byPass << QStringLiteral("%1=%2").arg(p.key()).arg(p.value());
            std::printf("  %-9s %7d %6d %7.3f %6d %10d %10d  %s\n", qPrintable(it.key()), t.markers, t.found,
                        t.markers ? double(t.found) / t.markers : 0.0, t.wrong, t.suggestedRight, t.suggestedWrong,
                        qPrintable(byPass.join(u' ')));
            if (it.key() == QLatin1String("motion") || it.key() == QLatin1String("defocus")) {
                blurred.markers += t.markers;
                blurred.found += t.found;
                blurred.wrong += t.wrong;
            }
        }
        if (blurred.markers)
            std::printf("  %-9s %7d %6d %7.3f %6d\n", "blurred", blurred.markers, blurred.found,
                        double(blurred.found) / blurred.markers, blurred.wrong);
    }
    return 0;
}
