// The camera-like evaluation set: markers on light plates over real photographs, with the
// sizes, blur, occlusion and border cuts of a robot's camera, and camera passes over them.
#include "demo/demogenerator.h"

#include "demo/demorender.h"
#include "detection/arucoadapter.h"
#include "domain/markerset.h"
#include "media/blur.h"

#include <QDirIterator>
#include <QFileInfo>
#include <QImageReader>
#include <QRegularExpression>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace markerlabel {

using namespace demorender;

namespace {
// A crop of `photo` covering `size`, zoomed in up to 1.6 times and maybe mirrored.
cv::Mat photoBackground(const cv::Mat &photo, cv::RNG &rng, cv::Size size)
{
    const double cover =
        std::max(double(size.width) / photo.cols, double(size.height) / photo.rows);
    const double scale = cover * rng.uniform(1.0, 1.6);
    const cv::Size scaledSize(std::max(size.width, int(std::ceil(photo.cols * scale))),
                              std::max(size.height, int(std::ceil(photo.rows * scale))));
    cv::Mat scaled;
    cv::resize(photo, scaled, scaledSize, 0, 0, cv::INTER_AREA);
    const int x = rng.uniform(0, scaled.cols - size.width + 1);
    const int y = rng.uniform(0, scaled.rows - size.height + 1);
    cv::Mat crop = scaled(cv::Rect(x, y, size.width, size.height)).clone();
    if (rng.uniform(0, 2))
        cv::flip(crop, crop, 1);
    cv::Mat f;
    crop.convertTo(f, CV_32FC3);
    return f;
}

// Something in front of the marker (a cable, a gripper, a hand): a wedge over one corner covering
// about a fifth to a third of it, in a colour of the scene behind.
void occludeCorner(cv::Mat &image, const Quad &q, cv::RNG &rng)
{
    const int k = rng.uniform(0, 4);
    const double t = rng.uniform(0.35, 0.6);
    const cv::Point2f a = q[size_t(k)], b = q[size_t((k + 1) % 4)], d = q[size_t((k + 3) % 4)];
    const cv::Point2f centre = (q[0] + q[1] + q[2] + q[3]) * 0.25f;
    const std::array<cv::Point2f, 4> outward{
        a + (a - centre) * 0.3f, a + (b - a) * float(t) + (a - centre) * 0.15f,
        a + (centre - a) * float(t * 0.9), a + (d - a) * float(t) + (a - centre) * 0.15f};
    std::vector<cv::Point> poly;
    for (const cv::Point2f &p : outward)
        poly.emplace_back(int(std::round(p.x)), int(std::round(p.y)));
    const cv::Point2f sample = a + (a - centre) * 0.6f;
    const int sx = std::clamp(int(sample.x), 0, image.cols - 1),
              sy = std::clamp(int(sample.y), 0, image.rows - 1);
    const cv::Vec3f colour = image.at<cv::Vec3f>(sy, sx) * float(rng.uniform(0.5, 1.0));
    cv::fillConvexPoly(image, poly, cv::Scalar(colour[0], colour[1], colour[2]), cv::LINE_AA);
}

// Marker sides from 40 to 200 px, small ones as often as large ones (log-uniform): a robot sees
// most machines from afar.
double cameraMarkerSide(cv::RNG &rng)
{
    return 40.0 * std::pow(5.0, rng.uniform(0.0, 1.0));
}

struct Placed {
    Placement placement;
    bool cut = false, occluded = false;
};

// One to three whitelisted markers at sizes a robot sees, one in five frames a foreign one, one
// in six a marker cut by the border, one in ten occluded at a corner.
std::vector<Placed> placeCameraMarkers(bool negative, cv::RNG &rng, cv::Size size, int dictionaryId,
                                       const QList<int> &ids, std::vector<cv::Rect2f> &taken)
{
    std::vector<Placed> placed;
    const int markerCount = negative ? 0 : rng.uniform(1, 4);
    const bool foreign = rng.uniform(0, 5) == 0;
    const bool cut = rng.uniform(0, 6) == 0;
    for (int m = 0, attempts = 0; m < markerCount + int(foreign) + int(cut) && attempts < 300;
         ++attempts) {
        const double side = cameraMarkerSide(rng);
        const bool isCut = m == markerCount + int(foreign);
        // Drawn one by one, y first: the order of a call's arguments is unspecified, and the
        // same seed must give the same frames whatever the compiler (GCC drew y first).
        const float cy = float(rng.uniform(0.0, double(size.height)));
        const float cx = float(rng.uniform(0.0, double(size.width)));
        cv::Point2f centre(cx, cy);
        if (isCut) { // across one edge, a quarter to two thirds of it outside
            const double inside = side * rng.uniform(-0.15, 0.25);
            switch (rng.uniform(0, 4)) {
            case 0:
                centre.x = float(inside);
                break;
            case 1:
                centre.x = float(size.width - inside);
                break;
            case 2:
                centre.y = float(inside);
                break;
            default:
                centre.y = float(size.height - inside);
                break;
            }
        }
        const Quad q = makeQuad(rng, centre, side, 55, 30);
        const cv::Rect2f bounds = quadBounds(q, float(side * 0.3));
        const bool free = std::none_of(taken.cbegin(), taken.cend(), [&](const cv::Rect2f &t) {
            return (bounds & t).area() > 0;
        });
        if (!free || (!isCut && !fits(bounds, taken, size)))
            continue;
        taken.push_back(bounds);
        const bool isForeign = foreign && m == markerCount;
        int id = ids[rng.uniform(0, int(ids.size()))];
        if (isForeign)
            while (ids.contains(id))
                id = rng.uniform(0, aruco::dictionarySize(dictionaryId));
        placed.push_back({{q, id, !isForeign}, isCut, !isCut && rng.uniform(0, 10) == 0});
        ++m;
    }
    return placed;
}

// Still `i` of the camera-like set over `photo`: markers, distractors, lighting, its condition.
RenderedFrame renderCameraStill(int i, cv::RNG &rng, cv::Size size, int dictionaryId,
                                const QList<int> &ids, const cv::Mat &photo)
{
    RenderedFrame out;
    DemoFrame &frame = out.frame;
    frame.file = QStringLiteral("camera/CAM_%1.jpg").arg(i + 1, 4, 10, QChar(u'0'));
    const int kind = i % 20;
    frame.condition = kind < 6    ? QStringLiteral("sharp")
                      : kind < 13 ? QStringLiteral("motion")
                      : kind < 17 ? QStringLiteral("defocus")
                                  : QStringLiteral("negative");
    cv::Mat &image = out.image;
    image = photoBackground(photo, rng, size);
    std::vector<cv::Rect2f> taken;
    const std::vector<Placed> placed = placeCameraMarkers(
        frame.condition == QLatin1String("negative"), rng, size, dictionaryId, ids, taken);
    const int distractors = rng.uniform(0, 3);
    for (int d = 0, attempts = 0; d < distractors && attempts < 200; ++attempts) {
        const double side = rng.uniform(40.0, 180.0);
        const float cy = float(rng.uniform(0.0, double(size.height))); // y first, as above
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
    for (const Placed &p : placed) {
        pasteTexture(image, markerTexture(dictionaryId, p.placement.id, rng), p.placement.quad);
        if (p.occluded)
            occludeCorner(image, p.placement.quad, rng);
        DemoMarker marker{p.placement.id, toCorners(p.placement.quad), p.placement.whitelisted};
        marker.cut = p.cut;
        marker.occluded = p.occluded;
        frame.markers.append(marker);
    }
    applyLighting(image, rng);
    if (frame.condition == QLatin1String("motion")) {
        frame.motionLength = rng.uniform(4.0, 30.0);
        frame.motionAngle = rng.uniform(0.0, 180.0);
        blur::motion(image, frame.motionLength, frame.motionAngle);
    } else if (frame.condition == QLatin1String("defocus")) {
        frame.defocusRadius = rng.uniform(2.0, 8.0);
        blur::defocus(image, frame.defocusRadius);
    }
    out.noise = rng.uniform(2.0, 7.0);
    out.quality = rng.uniform(55, 93);
    return out;
}
} // namespace

QStringList DemoGenerator::backgroundPhotos(const QString &folder)
{
    QStringList photos;
    QDirIterator it(folder,
                    {QStringLiteral("*.jpg"), QStringLiteral("*.jpeg"), QStringLiteral("*.png")},
                    QDir::Files, QDirIterator::Subdirectories);
    // Names of images that show markers, boards or calibration patterns: they would add
    // markers the ground truth does not know.
    static const QRegularExpression markerLike(
        QStringLiteral("aruco|charuco|board|chess|calib|marker|^left|^right|pattern|qr|apriltag|"
                       "text|digits|letter|sudoku|"
                       "logo|cards|notes|gradient|mask|ellipses|blob|^pic\\d|^ml\\.|^box"),
        QRegularExpression::CaseInsensitiveOption);
    while (it.hasNext()) {
        const QString path = it.next();
        if (markerLike.match(QFileInfo(path).fileName()).hasMatch())
            continue;
        const QImageReader reader(path);
        const QSize size = reader.size();
        if (size.width() >= 320 && size.height() >= 320)
            photos << path;
    }
    photos.sort();
    return photos;
}

QList<DemoFrame> DemoGenerator::generateCameraSet(const QString &dir,
                                                  const CameraSetOptions &options, QString *error,
                                                  const Progress &progress)
{
    QString message;
    auto failed = [&](const QString &text) {
        if (error)
            *error = text;
        return QList<DemoFrame>();
    };
    std::vector<cv::Mat> photos;
    for (const QString &path : options.backgrounds) {
        cv::Mat photo = cv::imread(path.toStdString(), cv::IMREAD_COLOR);
        if (photo.empty())
            return failed(QStringLiteral("cannot read the background photo %1").arg(path));
        photos.push_back(photo);
    }
    if (photos.empty())
        return failed(QStringLiteral("no background photos given"));
    const QDir root(dir);
    if (!writableDemoFolder(dir,
                            {QStringLiteral("camera"), QStringLiteral("camera_pass_a"),
                             QStringLiteral("camera_pass_b")},
                            &message))
        return failed(message);
    if (!makeFolders(root,
                     {QStringLiteral("camera"), QStringLiteral("camera_pass_a"),
                      QStringLiteral("camera_pass_b")},
                     &message))
        return failed(message);

    const int dictionaryId = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    const QList<int> ids = MarkerSet::preset(QStringLiteral("rcll"))->whitelist();
    const cv::Size size(options.size.width(), options.size.height());
    cv::RNG rng(options.seed * 0xD1B54A32D192ED03ULL + 7);
    QList<DemoFrame> frames;
    const int total = options.frames + options.sequences * options.sequenceLength;
    auto photo = [&]() -> const cv::Mat & {
        return photos[size_t(rng.uniform(0, int(photos.size())))];
    };

    for (int i = 0; i < options.frames; ++i) {
        const RenderedFrame still = renderCameraStill(i, rng, size, dictionaryId, ids, photo());
        if (!writeJpeg(still.image, root.filePath(still.frame.file), still.quality, rng,
                       still.noise, &message))
            return failed(message);
        frames.append(still.frame);
        if (progress)
            progress(int(frames.size()), total);
    }

    // Camera passes as in the demo set, over a photograph: the first motion-blurred, the second
    // going in and out of focus.
    PassStyle style;
    style.folders = {QStringLiteral("camera_pass_a"), QStringLiteral("camera_pass_b")};
    style.sideMin = 70, style.maxYaw = 35, style.maxRoll = 12, style.qualityMin = 65,
    style.noiseMin = 2, style.noiseMax = 6;
    style.maxTilt = 10, style.maxMotion = 30, style.defocusPeak = 7.5;
    for (int s = 0; s < options.sequences; ++s)
        if (!renderPass(
                root, s, options.sequenceLength, size, style, rng, dictionaryId, ids,
                [&](cv::Size canvas) { return photoBackground(photo(), rng, canvas); }, frames,
                &message,
                [&] {
                    if (progress)
                        progress(int(frames.size()), total);
                }))
            return failed(message);
    if (!writeGroundTruth(root, options.seed, size, QStringLiteral("camera"), frames, &message))
        return failed(message);
    return frames;
}

} // namespace markerlabel
