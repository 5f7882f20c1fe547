#include "evaltruth.h"

#include "demo/demogenerator.h"
#include "detection/framedetector.h"
#include "media/blur.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>

namespace markerlabel::eval {

namespace {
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
} // namespace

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
} // namespace markerlabel::eval
