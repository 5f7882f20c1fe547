#include "demo/demorender.h"

#include "detection/arucoadapter.h"
#include "media/blur.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace markerlabel::demorender {

namespace {
constexpr int kCell = 24;              // marker texture resolution per cell
constexpr int kMarkerSide = 7 * kCell; // outer black square: 7 x 7 cells
constexpr int kQuiet = kCell * 3 / 2;  // white paper around it
constexpr int kCanvas = kMarkerSide + 2 * kQuiet;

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
} // namespace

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

bool fits(const cv::Rect2f &r, const std::vector<cv::Rect2f> &taken, cv::Size size)
{
    if (r.x < 4 || r.y < 4 || r.br().x > size.width - 4 || r.br().y > size.height - 4)
        return false;
    for (const cv::Rect2f &t : taken)
        if ((r & t).area() > 0)
            return false;
    return true;
}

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

bool makeFolders(const QDir &root, const QStringList &folders, QString *error)
{
    for (const QString &sub : folders)
        if (!QDir().mkpath(root.filePath(sub))) {
            *error = QStringLiteral("cannot create %1").arg(root.filePath(sub));
            return false;
        }
    return true;
}

} // namespace markerlabel::demorender
