#include "demo/demogenerator.h"

#include "detection/arucoadapter.h"
#include "domain/markerset.h"
#include "media/blur.h"

#include <QDir>
#include <QDirIterator>
#include <QFileInfo>
#include <QImageReader>
#include <QRegularExpression>

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <algorithm>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace markerlabel {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kCell = 24;              // marker texture resolution per cell
constexpr int kMarkerSide = 7 * kCell; // outer black square: 7 x 7 cells
constexpr int kQuiet = kCell * 3 / 2;  // white paper around it
constexpr int kCanvas = kMarkerSide + 2 * kQuiet;

using Quad = std::array<cv::Point2f, 4>;

Quad makeQuad(cv::RNG &rng, cv::Point2f centre, double side, double maxYawDeg, double maxRollDeg)
{
    const double yaw = rng.uniform(-maxYawDeg, maxYawDeg) * kPi / 180;
    const double roll = rng.uniform(-maxRollDeg, maxRollDeg) * kPi / 180;
    const double keystone = rng.uniform(-0.12, 0.12);
    const double h = side / 2;
    Quad q{cv::Point2f(-h, -h), cv::Point2f(h, -h), cv::Point2f(h, h), cv::Point2f(-h, h)};
    for (cv::Point2f &p : q) {
        const double x = p.x * std::cos(yaw);
        const double y = p.y * (1.0 + keystone * (p.x / h)); // nearer edge looks taller
        p = cv::Point2f(float(centre.x + x * std::cos(roll) - y * std::sin(roll)),
                        float(centre.y + x * std::sin(roll) + y * std::cos(roll)));
    }
    return q;
}

cv::Rect2f quadBounds(const Quad &q, float pad)
{
    const cv::Rect2f r = cv::boundingRect(std::vector<cv::Point2f>(q.begin(), q.end()));
    return cv::Rect2f(r.x - pad, r.y - pad, r.width + 2 * pad, r.height + 2 * pad);
}

// Pastes `texture` (8UC3, kCanvas square, marker square at [kQuiet, kQuiet + kMarkerSide]) so that
// its marker square lands on `quad`.
void pasteTexture(cv::Mat &frame, const cv::Mat &texture, const Quad &quad)
{
    const std::array<cv::Point2f, 4> src{cv::Point2f(kQuiet, kQuiet),
                                         cv::Point2f(kQuiet + kMarkerSide, kQuiet),
                                         cv::Point2f(kQuiet + kMarkerSide, kQuiet + kMarkerSide),
                                         cv::Point2f(kQuiet, kQuiet + kMarkerSide)};
    cv::Mat H = cv::getPerspectiveTransform(src.data(), quad.data());
    std::vector<cv::Point2f> outer{cv::Point2f(0, 0), cv::Point2f(kCanvas, 0),
                                   cv::Point2f(kCanvas, kCanvas), cv::Point2f(0, kCanvas)};
    std::vector<cv::Point2f> mapped;
    cv::perspectiveTransform(outer, mapped, H);
    cv::Rect roi = cv::boundingRect(mapped) & cv::Rect(0, 0, frame.cols, frame.rows);
    if (roi.empty())
        return;
    cv::Mat shift = (cv::Mat_<double>(3, 3) << 1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1);
    H = shift * H;
    cv::Mat warped, mask;
    cv::warpPerspective(texture, warped, H, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpPerspective(cv::Mat(texture.size(), CV_32F, cv::Scalar(1)), mask, H, roi.size(),
                        cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::Mat target = frame(roi);
    for (int y = 0; y < roi.height; ++y) {
        auto *t = target.ptr<cv::Vec3f>(y);
        const auto *w = warped.ptr<cv::Vec3f>(y);
        const auto *m = mask.ptr<float>(y);
        for (int x = 0; x < roi.width; ++x)
            t[x] = t[x] * (1 - m[x]) + w[x] * m[x];
    }
}

cv::Mat paperTexture(const cv::Mat &pattern255, cv::RNG &rng)
{
    // pattern255: kCanvas square, 0 = ink, 255 = paper.
    const float paper = float(rng.uniform(185.0, 240.0));
    const float ink = float(rng.uniform(15.0, 50.0));
    cv::Mat f;
    pattern255.convertTo(f, CV_32F, (paper - ink) / 255.0, ink);
    cv::Mat colour;
    cv::cvtColor(f, colour, cv::COLOR_GRAY2BGR);
    return colour;
}

cv::Mat markerTexture(int dictionaryId, int id, cv::RNG &rng)
{
    cv::Mat pattern(kCanvas, kCanvas, CV_8U, cv::Scalar(255));
    aruco::renderMarker(dictionaryId, id, kMarkerSide)
        .copyTo(pattern(cv::Rect(kQuiet, kQuiet, kMarkerSide, kMarkerSide)));
    return paperTexture(pattern, rng);
}

// Things a detector may take for a marker: black squares, frames, checkerboards, dense grids.
cv::Mat distractorTexture(cv::RNG &rng)
{
    cv::Mat pattern(kCanvas, kCanvas, CV_8U, cv::Scalar(255));
    const cv::Rect square(kQuiet, kQuiet, kMarkerSide, kMarkerSide);
    switch (rng.uniform(0, 4)) {
    case 0:
        pattern(square).setTo(0);
        break;
    case 1:
        pattern(square).setTo(0);
        pattern(cv::Rect(kQuiet + 2 * kCell, kQuiet + 2 * kCell, 3 * kCell, 3 * kCell)).setTo(255);
        break;
    case 2: {
        const int n = rng.uniform(3, 5);
        const int c = kMarkerSide / n;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                if ((x + y) % 2 == 0)
                    pattern(cv::Rect(kQuiet + x * c, kQuiet + y * c, c, c)).setTo(0);
        break;
    }
    default: {
        // A 10 x 10 grid of random cells: too fine for a 7 x 7 ArUco to decode.
        pattern(square).setTo(0);
        const int c = kMarkerSide / 12;
        for (int y = 1; y < 11; ++y)
            for (int x = 1; x < 11; ++x)
                if (rng.uniform(0, 2))
                    pattern(cv::Rect(kQuiet + x * c + 2, kQuiet + y * c + 2, c, c)).setTo(255);
        break;
    }
    }
    return paperTexture(pattern, rng);
}

cv::Mat background(cv::RNG &rng, cv::Size size)
{
    // Each draw on its own line: the order of arguments is unspecified in C++, and the same seed
    // must give the same bytes with every compiler (the order is the one GCC used).
    const int smallCols = rng.uniform(4, 9);
    const int smallRows = rng.uniform(3, 7);
    cv::Mat small(smallRows, smallCols, CV_32FC3);
    rng.fill(small, cv::RNG::UNIFORM, cv::Scalar::all(30), cv::Scalar::all(220));
    cv::Mat bg;
    cv::resize(small, bg, size, 0, 0, cv::INTER_CUBIC);
    // Machines, walls, floor markings.
    const int shapes = rng.uniform(5, 14);
    for (int i = 0; i < shapes; ++i) {
        const int red = rng.uniform(10, 245);
        const int green = rng.uniform(10, 245);
        const int blue = rng.uniform(10, 245);
        const cv::Scalar colour(blue, green, red);
        const int ay = rng.uniform(-100, size.height);
        const int ax = rng.uniform(-100, size.width);
        const cv::Point a(ax, ay);
        const int by = a.y + rng.uniform(40, 400);
        const int bx = a.x + rng.uniform(40, 500);
        const cv::Point b(bx, by);
        if (rng.uniform(0, 3) == 0)
            cv::line(bg, a, b, colour, rng.uniform(2, 12), cv::LINE_AA);
        else
            cv::rectangle(bg, a, b, colour, rng.uniform(0, 2) ? cv::FILLED : rng.uniform(2, 8),
                          cv::LINE_AA);
    }
    cv::Mat grain(size.height / 8, size.width / 8, CV_32FC3), grainBig;
    rng.fill(grain, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(10));
    cv::resize(grain, grainBig, size, 0, 0, cv::INTER_LINEAR);
    bg += grainBig;
    return bg;
}

void applyLighting(cv::Mat &frame, cv::RNG &rng)
{
    const double base = rng.uniform(0.55, 1.2), gx = rng.uniform(-0.5, 0.5),
                 gy = rng.uniform(-0.4, 0.4);
    const double vignette = rng.uniform(0.0, 0.6);
    for (int y = 0; y < frame.rows; ++y) {
        const double ny = double(y) / frame.rows - 0.5;
        auto *row = frame.ptr<cv::Vec3f>(y);
        for (int x = 0; x < frame.cols; ++x) {
            const double nx = double(x) / frame.cols - 0.5;
            const double gain =
                std::clamp(base + gx * nx + gy * ny - vignette * (nx * nx + ny * ny), 0.25, 1.5);
            row[x] *= float(gain);
        }
    }
}

bool writeJpeg(const cv::Mat &frameF, const QString &path, int quality, cv::RNG &rng,
               double noiseSigma, QString *error)
{
    cv::Mat noisy = frameF.clone();
    cv::Mat noise(frameF.size(), CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(noiseSigma));
    noisy += noise;
    cv::Mat bytes8;
    noisy.convertTo(bytes8, CV_8UC3);
    std::vector<uchar> encoded;
    cv::imencode(".jpg", bytes8, encoded, {cv::IMWRITE_JPEG_QUALITY, quality});
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly) ||
        file.write(reinterpret_cast<const char *>(encoded.data()), qint64(encoded.size())) < 0 ||
        !file.commit()) {
        *error = QStringLiteral("cannot write %1: %2").arg(path, file.errorString());
        return false;
    }
    return true;
}

Corners toCorners(const Quad &q)
{
    Corners c;
    for (int i = 0; i < 4; ++i)
        c[i] = QPointF(q[i].x, q[i].y);
    return c;
}

QJsonObject frameJson(const DemoFrame &f)
{
    QJsonArray markers;
    for (const DemoMarker &m : f.markers) {
        QJsonArray corners;
        for (const QPointF &p : m.corners)
            corners.append(QJsonArray{p.x(), p.y()});
        QJsonObject marker{{"id", m.id}, {"corners", corners}, {"whitelisted", m.whitelisted}};
        if (m.cut)
            marker.insert(QStringLiteral("cut"), true);
        if (m.occluded)
            marker.insert(QStringLiteral("occluded"), true);
        markers.append(marker);
    }
    return QJsonObject{{"file", f.file},
                       {"condition", f.condition},
                       {"motion_length", f.motionLength},
                       {"motion_angle", f.motionAngle},
                       {"defocus_radius", f.defocusRadius},
                       {"sequence", f.sequence},
                       {"markers", markers}};
}

struct Placement {
    Quad quad;
    int id;
    bool whitelisted;
};

bool fits(const cv::Rect2f &r, const std::vector<cv::Rect2f> &taken, cv::Size size)
{
    if (r.x < 4 || r.y < 4 || r.br().x > size.width - 4 || r.br().y > size.height - 4)
        return false;
    for (const cv::Rect2f &t : taken)
        if ((r & t).area() > 0)
            return false;
    return true;
}

// How a camera pass is rendered; the defaults are the demo set's.
struct PassStyle {
    std::array<QString, 2> folders; // motion pass, focus pass
    double sideMin = 100, sideMax = 140, maxYaw = 30, maxRoll = 10;
    int qualityMin = 75;
    double noiseMin = 1, noiseMax = 4, maxTilt = 8, maxMotion = 1e9, defocusPeak = 8.5;
};

// Pass `s` (even: motion blur strongest in the middle, odd: defocus): a camera moving past two
// markers of one machine; the scene is a wide canvas, each frame a moving crop of it. A pan of
// about 60 px per frame on average: fast enough to blur, slow enough to overlap.
bool renderPass(const QDir &root, int s, int length, cv::Size size, const PassStyle &style,
                cv::RNG &rng, int dictionaryId, const QList<int> &ids,
                const std::function<cv::Mat(cv::Size)> &makeScene, QList<DemoFrame> &frames,
                QString *error, const std::function<void()> &onFrame)
{
    const int travel = std::min(700, 60 * std::max(1, length - 1));
    const QString folder = style.folders[size_t(s % 2)];
    const cv::Size canvasSize(size.width + travel, size.height + 80);
    cv::Mat scene = makeScene(canvasSize);
    std::vector<Placement> placed;
    const int machine = rng.uniform(0, 14) * 2; // an output/input pair of one machine
    for (int m = 0; m < 2; ++m) {
        const double side = rng.uniform(style.sideMin, style.sideMax);
        // Inside [travel, width] on the canvas, the part every crop of the pass shows.
        const int dy = rng.uniform(-150, 150);
        const int dx = rng.uniform(-15, 15);
        const cv::Point2f centre(float(travel + 130 + m * 230 + dx), float(size.height / 2 + dy));
        const Quad q = makeQuad(rng, centre, side, style.maxYaw, style.maxRoll);
        placed.push_back({q, ids[machine + m], true});
        pasteTexture(scene, markerTexture(dictionaryId, ids[machine + m], rng), q);
    }
    applyLighting(scene, rng);
    const int quality = rng.uniform(style.qualityMin, 96);
    const double noise = rng.uniform(style.noiseMin, style.noiseMax);
    const double angle = rng.uniform(-style.maxTilt, style.maxTilt);
    for (int k = 0; k < length; ++k) {
        const double t = length > 1 ? double(k) / (length - 1) : 0;
        // Slow at both ends, fastest (and most blurred) in the middle.
        const double x = travel * (t - std::sin(2 * kPi * t) / (2 * kPi));
        const double speed = travel / double(std::max(1, length - 1)) * (1 - std::cos(2 * kPi * t));
        const int ox = int(std::round(x));
        const int oy = int(std::round(40 + 30 * std::sin(kPi * t)));
        cv::Mat image = scene(cv::Rect(ox, oy, size.width, size.height)).clone();
        DemoFrame frame;
        frame.file = QStringLiteral("%1/frame_%2.jpg").arg(folder).arg(k + 1, 4, 10, QChar(u'0'));
        frame.sequence = s + 1;
        if (s % 2 == 0) {
            frame.condition = speed > 2 ? QStringLiteral("motion") : QStringLiteral("sharp");
            frame.motionLength = std::min(style.maxMotion, 0.45 * speed);
            frame.motionAngle = angle;
            blur::motion(image, frame.motionLength, frame.motionAngle);
        } else {
            frame.defocusRadius = 0.5 + style.defocusPeak * std::sin(kPi * t);
            frame.condition =
                frame.defocusRadius >= 0.8 ? QStringLiteral("defocus") : QStringLiteral("sharp");
            blur::defocus(image, frame.defocusRadius);
        }
        for (const Placement &p : placed) {
            Quad q = p.quad;
            for (cv::Point2f &pt : q)
                pt -= cv::Point2f(float(ox), float(oy));
            frame.markers.append({p.id, toCorners(q), true});
        }
        if (!writeJpeg(image, root.filePath(frame.file), quality, rng, noise, error))
            return false;
        frames.append(frame);
        onFrame();
    }
    return true;
}

// Only an empty folder or an earlier set of the same kind is written into: the demo's names
// (IMG_0001.jpg, ground_truth.json) are common enough to be a user's own files.
bool writableDemoFolder(const QString &dir, QStringList ours, QString *error)
{
    const QStringList entries =
        QDir(dir).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden | QDir::System);
    if (entries.isEmpty())
        return true;
    ours << QStringLiteral("ground_truth.json");
    QString why;
    if (std::all_of(entries.cbegin(), entries.cend(),
                    [&](const QString &e) { return ours.contains(e); }) &&
        !DemoGenerator::readGroundTruth(dir, &why).isEmpty())
        return true;
    *error = QStringLiteral(
                 "%1 is not empty and holds no earlier demo set; choose an empty or new folder")
                 .arg(dir);
    return false;
}

bool writeGroundTruth(const QDir &root, quint64 seed, cv::Size size, const QString &style,
                      const QList<DemoFrame> &frames, QString *error)
{
    QJsonArray framesJson;
    for (const DemoFrame &f : frames)
        framesJson.append(frameJson(f));
    const QJsonObject truth{{"dictionary", "DICT_ARUCO_ORIGINAL"},
                            {"style", style},
                            {"seed", qint64(seed)},
                            {"width", size.width},
                            {"height", size.height},
                            {"frames", framesJson}};
    QSaveFile file(root.filePath(QStringLiteral("ground_truth.json")));
    if (!file.open(QIODevice::WriteOnly) ||
        file.write(QJsonDocument(truth).toJson(QJsonDocument::Indented)) < 0 || !file.commit()) {
        *error = QStringLiteral("cannot write %1: %2").arg(file.fileName(), file.errorString());
        return false;
    }
    return true;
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
    for (const char *sub : {"stills", "sequence_a", "sequence_b"})
        if (!QDir().mkpath(root.filePath(QString::fromLatin1(sub))))
            return failed(
                QStringLiteral("cannot create %1").arg(root.filePath(QString::fromLatin1(sub))));

    const int dictionaryId = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    const QList<int> ids = MarkerSet::preset(QStringLiteral("rcll"))->whitelist();
    const int foreignIds[] = {7, 300, 555};
    const cv::Size size(options.size.width(), options.size.height());
    cv::RNG rng(options.seed * 0x9E3779B97F4A7C15ULL + 1);
    QList<DemoFrame> frames;
    const int total = options.stills + options.sequences * options.sequenceLength;

    for (int i = 0; i < options.stills; ++i) {
        DemoFrame frame;
        frame.file = QStringLiteral("stills/IMG_%1.jpg").arg(i + 1, 4, 10, QChar(u'0'));
        const int kind = i % 8;
        frame.condition = kind <= 2   ? QStringLiteral("sharp")
                          : kind <= 4 ? QStringLiteral("motion")
                          : kind == 5 ? QStringLiteral("defocus")
                          : kind == 6 ? QStringLiteral("negative")
                                      : QStringLiteral("sharp");
        cv::Mat image = background(rng, size);
        std::vector<cv::Rect2f> taken;
        std::vector<Placement> placed;
        const int markerCount =
            frame.condition == QLatin1String("negative") ? 0 : rng.uniform(1, 4);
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
        const double noiseSigma = rng.uniform(1.0, 6.0);
        const int quality = rng.uniform(60, 96);
        if (!writeJpeg(image, root.filePath(frame.file), quality, rng, noiseSigma, &message))
            return failed(message);
        frames.append(frame);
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
    for (const char *sub : {"camera", "camera_pass_a", "camera_pass_b"})
        if (!QDir().mkpath(root.filePath(QString::fromLatin1(sub))))
            return failed(
                QStringLiteral("cannot create %1").arg(root.filePath(QString::fromLatin1(sub))));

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
        DemoFrame frame;
        frame.file = QStringLiteral("camera/CAM_%1.jpg").arg(i + 1, 4, 10, QChar(u'0'));
        const int kind = i % 20;
        frame.condition = kind < 6    ? QStringLiteral("sharp")
                          : kind < 13 ? QStringLiteral("motion")
                          : kind < 17 ? QStringLiteral("defocus")
                                      : QStringLiteral("negative");
        cv::Mat image = photoBackground(photo(), rng, size);
        std::vector<cv::Rect2f> taken;
        struct Placed {
            Placement placement;
            bool cut = false, occluded = false;
        };
        std::vector<Placed> placed;
        const bool negative = frame.condition == QLatin1String("negative");
        const int markerCount = negative ? 0 : rng.uniform(1, 4);
        const bool foreign = rng.uniform(0, 5) == 0;
        const bool cut = rng.uniform(0, 6) == 0;
        for (int m = 0, attempts = 0; m < markerCount + int(foreign) + int(cut) && attempts < 300;
             ++attempts) {
            const double side = cameraMarkerSide(rng);
            const bool isCut = m == markerCount + int(foreign);
            cv::Point2f centre(float(rng.uniform(0.0, double(size.width))),
                               float(rng.uniform(0.0, double(size.height))));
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
        const int distractors = rng.uniform(0, 3);
        for (int d = 0, attempts = 0; d < distractors && attempts < 200; ++attempts) {
            const double side = rng.uniform(40.0, 180.0);
            const cv::Point2f centre(float(rng.uniform(0.0, double(size.width))),
                                     float(rng.uniform(0.0, double(size.height))));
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
        const double noiseSigma = rng.uniform(2.0, 7.0);
        const int quality = rng.uniform(55, 93);
        if (!writeJpeg(image, root.filePath(frame.file), quality, rng, noiseSigma, &message))
            return failed(message);
        frames.append(frame);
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
