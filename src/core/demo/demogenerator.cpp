#include "demo/demogenerator.h"

#include "demo/demorender.h"
#include "detection/arucoadapter.h"
#include "domain/markerset.h"
#include "media/blur.h"

#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

namespace markerlabel {

using namespace demorender;

namespace {
// Still `i` of the demo set: one to three whitelisted markers (a foreign one every 20th),
// distractors, and the condition of its place in a cycle of eight.
RenderedFrame renderStill(int i, cv::RNG &rng, cv::Size size, int dictionaryId,
                          const QList<int> &ids)
{
    const int foreignIds[] = {7, 300, 555};
    RenderedFrame out;
    DemoFrame &frame = out.frame;
    cv::Mat &image = out.image;
    frame.file = QStringLiteral("stills/IMG_%1.jpg").arg(i + 1, 4, 10, QChar(u'0'));
    const int kind = i % 8;
    frame.condition = kind <= 2   ? QStringLiteral("sharp")
                      : kind <= 4 ? QStringLiteral("motion")
                      : kind == 5 ? QStringLiteral("defocus")
                      : kind == 6 ? QStringLiteral("negative")
                                  : QStringLiteral("sharp");
    image = background(rng, size);
    std::vector<cv::Rect2f> taken;
    std::vector<Placement> placed;
    const int markerCount = frame.condition == QLatin1String("negative") ? 0 : rng.uniform(1, 4);
    const bool foreign = i % 20 == 9;
    for (int m = 0, attempts = 0; m < markerCount + (foreign ? 1 : 0) && attempts < 200;
         ++attempts) {
        const double side = rng.uniform(60.0, 240.0);
        const float cy = float(rng.uniform(0.0, double(size.height)));
        const float cx = float(rng.uniform(0.0, double(size.width)));
        const cv::Point2f centre(cx, cy);
        const Quad q = makeQuad(rng, centre, side, 55, kind == 7 ? 180 : 35);
        const cv::Rect2f bounds = quadBounds(q, float(side * 0.3));
        if (!fits(bounds, taken, size))
            continue;
        taken.push_back(bounds);
        const bool isForeign = m == markerCount;
        placed.push_back(
            {q, isForeign ? foreignIds[(i / 20) % 3] : ids[rng.uniform(0, int(ids.size()))],
             !isForeign});
        ++m;
    }
    const int distractors = kind >= 6 ? rng.uniform(1, 4) : rng.uniform(0, 2);
    for (int d = 0, attempts = 0; d < distractors && attempts < 200; ++attempts) {
        const double side = rng.uniform(50.0, 200.0);
        const float cy = float(rng.uniform(0.0, double(size.height)));
        const float cx = float(rng.uniform(0.0, double(size.width)));
        const cv::Point2f centre(cx, cy);
        const Quad q = makeQuad(rng, centre, side, 45, 40);
        const cv::Rect2f bounds = quadBounds(q, float(side * 0.3));
        if (!fits(bounds, taken, size))
            continue;
        taken.push_back(bounds);
        pasteTexture(image, distractorTexture(rng), q);
        ++d;
    }
    for (const Placement &p : placed) {
        pasteTexture(image, markerTexture(dictionaryId, p.id, rng), p.quad);
        frame.markers.append({p.id, toCorners(p.quad), p.whitelisted});
    }
    applyLighting(image, rng);
    if (frame.condition == QLatin1String("motion")) {
        frame.motionLength = rng.uniform(4.0, 40.0);
        const double tilt = rng.uniform(-30.0, 30.0);
        frame.motionAngle = tilt + (rng.uniform(0, 4) == 0 ? 90 : 0);
        blur::motion(image, frame.motionLength, frame.motionAngle);
    } else if (frame.condition == QLatin1String("defocus")) {
        frame.defocusRadius = rng.uniform(2.0, 10.0);
        blur::defocus(image, frame.defocusRadius);
    }
    out.noise = rng.uniform(1.0, 6.0);
    out.quality = rng.uniform(60, 96);
    return out;
}
} // namespace

QList<DemoFrame> DemoGenerator::generate(const QString &dir, const DemoOptions &options,
                                         QString *error, const Progress &progress)
{
    QString message;
    auto failed = [&](const QString &text) {
        if (error)
            *error = text;
        return QList<DemoFrame>();
    };
    const QDir root(dir);
    if (!writableDemoFolder(
            dir,
            {QStringLiteral("stills"), QStringLiteral("sequence_a"), QStringLiteral("sequence_b")},
            &message))
        return failed(message);
    if (!makeFolders(
            root,
            {QStringLiteral("stills"), QStringLiteral("sequence_a"), QStringLiteral("sequence_b")},
            &message))
        return failed(message);

    const int dictionaryId = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    const QList<int> ids = MarkerSet::preset(QStringLiteral("rcll"))->whitelist();
    const cv::Size size(options.size.width(), options.size.height());
    cv::RNG rng(options.seed * 0x9E3779B97F4A7C15ULL + 1);
    QList<DemoFrame> frames;
    const int total = options.stills + options.sequences * options.sequenceLength;

    for (int i = 0; i < options.stills; ++i) {
        const RenderedFrame still = renderStill(i, rng, size, dictionaryId, ids);
        if (!writeJpeg(still.image, root.filePath(still.frame.file), still.quality, rng,
                       still.noise, &message))
            return failed(message);
        frames.append(still.frame);
        if (progress)
            progress(int(frames.size()), total);
    }

    // Sequences: a camera passing a machine; the scene is a wide canvas, the frame a moving crop.
    PassStyle style;
    style.folders = {QStringLiteral("sequence_a"), QStringLiteral("sequence_b")};
    for (int s = 0; s < options.sequences; ++s)
        if (!renderPass(
                root, s, options.sequenceLength, size, style, rng, dictionaryId, ids,
                [&](cv::Size canvas) { return background(rng, canvas); }, frames, &message,
                [&] {
                    if (progress)
                        progress(int(frames.size()), total);
                }))
            return failed(message);

    if (!writeGroundTruth(root, options.seed, size, QStringLiteral("demo"), frames, &message))
        return failed(message);
    return frames;
}

QList<DemoFrame> DemoGenerator::readGroundTruth(const QString &dir, QString *error)
{
    QFile file(QDir(dir).filePath(QStringLiteral("ground_truth.json")));
    if (!file.open(QIODevice::ReadOnly)) {
        if (error)
            *error = QStringLiteral("cannot read %1: %2").arg(file.fileName(), file.errorString());
        return {};
    }
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(file.readAll(), &parseError);
    if (doc.isNull()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(file.fileName(), parseError.errorString());
        return {};
    }
    QList<DemoFrame> frames;
    for (const QJsonValue &v : doc.object().value(QLatin1String("frames")).toArray()) {
        const QJsonObject o = v.toObject();
        DemoFrame f;
        f.file = o.value(QLatin1String("file")).toString();
        f.condition = o.value(QLatin1String("condition")).toString();
        f.motionLength = o.value(QLatin1String("motion_length")).toDouble();
        f.motionAngle = o.value(QLatin1String("motion_angle")).toDouble();
        f.defocusRadius = o.value(QLatin1String("defocus_radius")).toDouble();
        f.sequence = o.value(QLatin1String("sequence")).toInt();
        for (const QJsonValue &mv : o.value(QLatin1String("markers")).toArray()) {
            const QJsonObject mo = mv.toObject();
            DemoMarker m;
            m.id = mo.value(QLatin1String("id")).toInt();
            m.whitelisted = mo.value(QLatin1String("whitelisted")).toBool(true);
            m.cut = mo.value(QLatin1String("cut")).toBool(false);
            m.occluded = mo.value(QLatin1String("occluded")).toBool(false);
            const QJsonArray corners = mo.value(QLatin1String("corners")).toArray();
            for (int i = 0; i < 4 && i < corners.size(); ++i)
                m.corners[i] =
                    QPointF(corners[i].toArray()[0].toDouble(), corners[i].toArray()[1].toDouble());
            f.markers.append(m);
        }
        frames.append(f);
    }
    return frames;
}

} // namespace markerlabel
