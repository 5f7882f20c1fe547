#include "detection/framedetector.h"

#include "detection/arucoadapter.h"
#include "detection/blurmeasure.h"
#include "detection/codescorer.h"
#include "detection/cutmarkers.h"
#include "detection/deblur.h"
#include "media/blur.h"
#include "media/cvimage.h"

#include <QJsonArray>
#include <QSet>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <vector>
#include <cmath>

namespace markerlabel {

namespace {
constexpr QSize signatureSize(32, 18);

double shortestSide(const aruco::Quad &q)
{
    double side = std::numeric_limits<double>::max();
    for (int i = 0; i < 4; ++i)
        side = std::min(side, double(cv::norm(q[i] - q[(i + 1) % 4])));
    return side;
}

Corners toCorners(const aruco::Quad &q)
{
    Corners c;
    for (int i = 0; i < 4; ++i)
        c[i] = QPointF(q[i].x, q[i].y);
    return c;
}

// Variance of the Laplacian of the half-size image: halving averages sensor noise away (at full
// size noise made heavily blurred frames look sharp) and keeps the edges of anything in focus.
double sharpnessOf(const cv::Mat &half)
{
    cv::Mat laplacian;
    cv::Laplacian(half, laplacian, CV_16S); // 16-bit holds any 3x3 Laplacian of 8-bit input
    cv::Scalar mean, stddev;
    cv::meanStdDev(laplacian, mean, stddev);
    return stddev[0] * stddev[0];
}

QByteArray signatureOf(const cv::Mat &gray)
{
    cv::Mat small;
    cv::resize(gray, small, cv::Size(signatureSize.width(), signatureSize.height()), 0, 0, cv::INTER_AREA);
    return QByteArray(reinterpret_cast<const char *>(small.data), int(small.total()));
}

// A rejected quad may be a marker OpenCV could not read: large enough, convex, roughly square,
// and with a marker's layout once rectified: a dark border around a mix of dark and light cells.
// Edge width, as a share of the marker's side, past which a marker counts as blurred: sharp demo
// and real markers measure up to 0.043 (0.30 of a DICT_ARUCO_ORIGINAL cell), blurred readable ones
// mostly more.
constexpr double kBlurredLabelEdge = 0.047;
// Wiener's noise-to-signal ratio for the demo's and real cameras' noise: 0.003 rings, 0.03
// leaves too much blur (measured on the demo's motion-blurred frames).
constexpr double kNoiseToSignal = 0.01;

// How wide, in image pixels, the black-white edges of the quad's square are: a sharp marker's
// edges are one or two pixels, blur widens them. Measured along both sides of the rectified square
// and the wider taken, because motion blur leaves edges parallel to the motion sharp.
double edgeWidth(const cv::Mat &gray, const aruco::Quad &q)
{
    constexpr int side = 64;
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0), cv::Point2f(side, side), cv::Point2f(0, side)};
    cv::Mat patch, gx, gy;
    cv::warpPerspective(gray, patch, cv::getPerspectiveTransform(q.data(), square.data()), cv::Size(side, side),
                        cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Sobel(patch, gx, CV_32F, 1, 0);
    cv::Sobel(patch, gy, CV_32F, 0, 1);
    auto percentile = [](const cv::Mat &m, double p) {
        std::vector<float> v(m.begin<float>(), m.end<float>());
        for (float &x : v)
            x = std::abs(x);
        std::nth_element(v.begin(), v.begin() + qsizetype(p * double(v.size() - 1)), v.end());
        return double(v[size_t(p * double(v.size() - 1))]);
    };
    cv::Mat values;
    patch.convertTo(values, CV_32F);
    const double range = percentile(values, 0.95) - percentile(values, 0.05);
    const double steepest = std::min(percentile(gx, 0.98), percentile(gy, 0.98)) / 8.0; // Sobel gains 8
    if (range < 10 || steepest <= 0)
        return 1e9; // no contrast: as blurred as it gets
    return range / steepest * shortestSide(q) / side;
}

// Worth decoding at all: four corners, convex, the longest side at most three times the shortest.
bool plausibleSquare(const aruco::Quad &q, double minSide)
{
    if (q.size() != 4 || shortestSide(q) < minSide || !cv::isContourConvex(std::vector<cv::Point2f>(q.begin(), q.end())))
        return false;
    double longest = 0;
    for (int i = 0; i < 4; ++i)
        longest = std::max(longest, double(cv::norm(q[size_t(i)] - q[size_t((i + 1) % 4)])));
    return longest <= 3.0 * shortestSide(q);
}

bool isMarkerLike(const cv::Mat &gray, const aruco::Quad &q, int minSide)
{
    if (!plausibleSquare(q, minSide))
        return false;
    constexpr int cell = 4, cells = 7, side = cell * cells;
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0), cv::Point2f(side, side),
                                            cv::Point2f(0, side)};
    cv::Mat rectified, binary;
    cv::warpPerspective(gray, rectified, cv::getPerspectiveTransform(q.data(), square.data()), cv::Size(side, side));
    cv::threshold(rectified, binary, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
    int borderDark = 0, innerDark = 0, borderCells = 0, innerCells = 0;
    for (int y = 0; y < cells; ++y) {
        for (int x = 0; x < cells; ++x) {
            const bool dark = cv::mean(binary(cv::Rect(x * cell, y * cell, cell, cell)))[0] < 128;
            const bool border = x == 0 || y == 0 || x == cells - 1 || y == cells - 1;
            (border ? borderCells : innerCells)++;
            if (dark)
                (border ? borderDark : innerDark)++;
        }
    }
    return borderDark >= 0.75 * borderCells && innerDark >= 0.15 * innerCells && innerDark <= 0.85 * innerCells;
}

bool overlapsAny(const aruco::Quad &q, const std::vector<aruco::Quad> &found)
{
    const cv::Rect2f box = cv::boundingRect(q);
    for (const aruco::Quad &f : found)
        if ((box & cv::Rect2f(cv::boundingRect(f))).area() > 0)
            return true;
    return false;
}
} // namespace

QStringList dictionaryNames() { return aruco::dictionaryNames(); }
bool isKnownDictionary(const QString &name) { return aruco::dictionaryId(name).has_value(); }
QString openCvVersion() { return aruco::openCvVersion(); }

QList<int> allMarkerIds(const QString &dictionary)
{
    QList<int> ids;
    if (const std::optional<int> id = aruco::dictionaryId(dictionary))
        for (int i = 0, n = aruco::dictionarySize(*id); i < n; ++i)
            ids.append(i);
    return ids;
}

namespace {
// Wider adaptive-threshold windows and a looser polygon fit find the blurred squares the defaults
// miss; the bit reading (and so the error correction) stays OpenCV's default.
aruco::DetectorTuning blurTuning()
{
    aruco::DetectorTuning t;
    // Three windows, as many as the defaults (3..23): eight (3..73 in steps of 10) read one
    // marker more of 236 blurred ones at nearly three times the cost.
    t.adaptiveThreshWinSizeMin = 23;
    t.adaptiveThreshWinSizeMax = 63;
    t.adaptiveThreshWinSizeStep = 20;
    t.polygonalApproxAccuracyRate = 0.05;
    t.minMarkerPerimeterRate = 0.02;
    return t;
}

struct Candidate {
    int id = 0;
    aruco::Quad quad;
    QString pass;
    bool plain = false; // found by OpenCV's defaults on the full image
    int view = 0;       // the image the pass read: two detectors on one image are one view of it
};

cv::Rect2f boxOf(const aruco::Quad &q) { return cv::boundingRect(q); }

double quadIou(const aruco::Quad &a, const aruco::Quad &b)
{
    const cv::Rect2f ra = boxOf(a), rb = boxOf(b);
    const double inter = (ra & rb).area();
    return inter / (ra.area() + rb.area() - inter);
}
} // namespace

struct FrameDetector::Impl {
    explicit Impl(int dictionary)
        : plain(dictionary, aruco::DetectorTuning{})
        , tuned(dictionary, blurTuning())
        , scorer(dictionary)
        , dictionaryId(dictionary)
    {
    }
    aruco::Detector plain; // OpenCV's defaults: the paper's conventional method
    aruco::Detector tuned;
    aruco::CodeScorer scorer;
    int dictionaryId = 0;
};

std::unique_ptr<FrameDetector> FrameDetector::create(const DetectorConfig &config, QString *error)
{
    const std::optional<int> dictionary = aruco::dictionaryId(config.markers.dictionary());
    if (!dictionary) {
        if (error)
            *error = QStringLiteral("unknown dictionary '%1' (known: %2)")
                         .arg(config.markers.dictionary(), aruco::dictionaryNames().join(QStringLiteral(", ")));
        return nullptr;
    }
    if (config.passes != QLatin1String("default") && config.passes != QLatin1String("robust")) {
        if (error)
            *error = QStringLiteral("unknown detector passes '%1' (known: robust, default)").arg(config.passes);
        return nullptr;
    }
    return std::unique_ptr<FrameDetector>(new FrameDetector(config, *dictionary));
}

FrameDetector::FrameDetector(const DetectorConfig &config, int dictionaryId)
    : m_config(config)
    , m_impl(std::make_unique<Impl>(dictionaryId))
{
}

FrameDetector::~FrameDetector() = default;

FrameDetection FrameDetector::detectFile(qint64 frameId, const QString &path) const
{
    FrameDetection result;
    result.frameId = frameId;
    DecodedImage decoded = decodeImage(path, true);
    if (decoded.pixels.empty()) {
        result.error = decoded.error;
        return result;
    }
    // OpenCV reports odd inputs by throwing; one frame's failure must never end a whole run.
    try {
        detectImage(decoded.pixels, result);
    } catch (const cv::Exception &e) {
        result = FrameDetection{};
        result.frameId = frameId;
        result.error = QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
    } catch (const std::exception &e) {
        result = FrameDetection{};
        result.frameId = frameId;
        result.error = QStringLiteral("detection failed: %1").arg(QString::fromLocal8Bit(e.what()));
    }
    return result;
}

FrameDetection FrameDetector::detectRegion(const QString &path, const QRectF &region) const
{
    FrameDetection result;
    DecodedImage decoded = decodeImage(path, true);
    if (decoded.pixels.empty()) {
        result.error = QStringLiteral("%1: %2").arg(path, decoded.error);
        return result;
    }
    const double pad = std::max(32.0, 0.5 * std::max(region.width(), region.height())); // streaks reach past a marker
    const cv::Rect wanted(cvFloor(region.left() - pad), cvFloor(region.top() - pad), cvCeil(region.width() + 2 * pad),
                          cvCeil(region.height() + 2 * pad));
    const cv::Rect crop = wanted & cv::Rect(0, 0, decoded.pixels.cols, decoded.pixels.rows);
    if (crop.width < 8 || crop.height < 8) {
        result.error = QStringLiteral("the region lies outside the image");
        return result;
    }
    try {
        detectImage(decoded.pixels(crop).clone(), result);
    } catch (const cv::Exception &e) {
        result = FrameDetection{};
        result.error = QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
        return result;
    }
    const QPointF offset(crop.x, crop.y);
    for (Label &l : result.labels) {
        for (QPointF &c : l.corners)
            c += offset;
        l.box = boundingBox(l.corners);
    }
    for (IgnoredMarker &m : result.ignored)
        for (QPointF &c : m.corners)
            c += offset;
    result.width = decoded.pixels.cols;
    result.height = decoded.pixels.rows;
    return result;
}

namespace {
// Soft decoding (CodeScorer): the best code's correlation with the cell means, its lead over the
// best other ID of the whole dictionary, and the border's darkness against the light margin.
// (On camera-set seeds 1-3, squares on the photographs' textures fit some code of the 1024 with
// a median of 0.71, blurred markers 0.90; what tells them apart is that the best code is one of
// the 28 whitelisted ones: at fit 0.7 and margin 0.03, 82 frames with a missed marker against 5
// others.)
constexpr double kSoftFit = 0.80;
constexpr double kSoftMargin = 0.10;
constexpr double kSoftBorder = 0.45;
// Weaker, as evidence of a missed marker only (flag, no label).
constexpr double kHintFit = 0.70;
constexpr double kHintMargin = 0.03;
// Below the smallest side, a plain read is kept only with a clear fit of its own code.
constexpr double kSmallFit = 0.85;
constexpr double kSmallMargin = 0.15; // DICT_ARUCO_ORIGINAL: a perfect read leads by about 0.2
constexpr int kSmallestReadable = 10;
// A square cut by the border (camera-set seeds 1-3: about 36 frames with a cut marker, 3 without).
constexpr int kCutVisibleBits = 6;
constexpr double kCutFit = 0.85;
constexpr double kCutBorder = 0.6;
constexpr double kCutClearBorder = 0.7; // px: 7 cells of under 1.5 px cannot be told apart

// One image a pass looked at: full size, half size, restored half, restored quarter.
struct View {
    const cv::Mat *image = nullptr;
    double scale = 1;
    const char *soft = ""; // the pass name of soft decoding on it
};

aruco::Quad scaled(const aruco::Quad &q, double factor)
{
    aruco::Quad out = q;
    for (cv::Point2f &p : out)
        p *= float(factor);
    return out;
}

bool softRead(const aruco::CodeScore &s)
{
    return s.id >= 0 && s.fit >= kSoftFit && s.margin >= kSoftMargin && s.borderDark >= kSoftBorder;
}

bool hint(const aruco::CodeScore &s)
{
    return s.id >= 0 && s.fit >= kHintFit && s.margin >= kHintMargin && s.borderDark >= kSoftBorder;
}
} // namespace

void FrameDetector::detectImage(const cv::Mat &gray, FrameDetection &result) const
{
    result.width = gray.cols;
    result.height = gray.rows;
    // Half size serves the sharpness score and the robust passes.
    cv::Mat half;
    if (gray.cols >= 4 && gray.rows >= 4)
        cv::resize(gray, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA); // downscaling shortens blur
    else
        half = gray;
    result.sharpness = sharpnessOf(half);
    result.signature = signatureOf(gray);

    std::vector<aruco::Quad> corners, rejected;
    std::vector<int> ids;
    m_impl->plain.detect(gray, corners, ids, rejected);
    // Blur: where OpenCV read markers, their own edges tell (cheap, and about the markers, not
    // the background); where it read none, the whole frame's directional blur.
    // (Only markers of the set count: a foreign marker says nothing about the frame's labels.)
    bool plainBlurred = false, anyAllowed = false;
    for (size_t i = 0; i < ids.size(); ++i)
        if (m_config.markers.allows(ids[i])) {
            anyAllowed = true;
            plainBlurred |= edgeWidth(gray, corners[i]) > kBlurredLabelEdge * shortestSide(corners[i]);
        }
    const bool frameBlurred = anyAllowed ? plainBlurred : blurmeasure::directionalBlur(half) > blurmeasure::kBlurredAbove;
    std::vector<Candidate> candidates;
    for (size_t i = 0; i < ids.size(); ++i)
        candidates.push_back({ids[i], corners[i], QStringLiteral("default"), true});
    int markerLike = 0;
    for (const aruco::Quad &q : rejected)
        if (isMarkerLike(gray, q, kSmallestReadable) && !overlapsAny(q, corners))
            ++markerLike;

    // Squares no pass could decode, in full-size coordinates: soft decoding's candidates.
    std::vector<aruco::Quad> unread = rejected;
    std::vector<View> views{{&gray, 1.0, "soft_full"}};
    cv::Mat restored, quarter, restoredQuarter;

    // Extra passes only where they can help: nothing found, marker-like squares left unread, or
    // a blurred frame. (A frame too small to hold a marker at half size has nothing to gain.)
    const bool robust = m_config.passes == QLatin1String("robust") && std::min(gray.cols, gray.rows) >= 2 * kSmallestReadable * 2;
    if (robust && (ids.empty() || markerLike > 0 || result.sharpness < m_config.lowSharpness || frameBlurred)) {
        int view = 0;
        auto run = [&](const aruco::Detector &detector, const cv::Mat &image, double scale, const QString &name) {
            std::vector<aruco::Quad> c, r;
            std::vector<int> found;
            try {
                detector.detect(image, c, found, r);
            } catch (const cv::Exception &) {
                return;
            }
            for (size_t i = 0; i < found.size(); ++i)
                candidates.push_back({found[i], scaled(c[i], 1.0 / scale), name, false, view});
            for (const aruco::Quad &q : r)
                unread.push_back(scaled(q, 1.0 / scale));
        };
        view = 1;
        views.push_back({&half, 0.5, "soft_half"});
        run(m_impl->plain, half, 0.5, QStringLiteral("half"));
        run(m_impl->tuned, half, 0.5, QStringLiteral("tuned_half"));
        // Motion blur longer than a cell defeats thresholding at any scale; undo it instead: the
        // streak estimated from the cepstrum, removed by Wiener deconvolution at half and at
        // quarter size. The two restorations differ in sampling, noise and ringing, so a marker
        // both read is no artefact of one of them. (The tuned detector on the restored half read
        // 1 marker more of 569 blurred ones at a third of the robust passes' time: dropped.) (The lengths a little under the estimate read
        // best: the cepstrum's peak sits about a pixel beyond the streak.)
        try { // a failed restoration costs its passes, never the frame's other labels
            if (const std::optional<deblur::MotionEstimate> motion = deblur::estimateMotion(half, 2.5, 30.0)) {
                restored = deblur::wienerDeconvolve(
                    half, blur::motionKernel(std::max(1.0, motion->length - 1.0), motion->angleDegrees), kNoiseToSignal);
                view = 2;
                views.push_back({&restored, 0.5, "soft_deblurred_half"});
                run(m_impl->plain, restored, 0.5, QStringLiteral("deblurred_half"));
                cv::resize(half, quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
                restoredQuarter = deblur::wienerDeconvolve(
                    quarter, blur::motionKernel(std::max(1.0, motion->length / 2 - 1.5), motion->angleDegrees), kNoiseToSignal);
                view = 3;
                views.push_back({&restoredQuarter, 0.25, "soft_deblurred_quarter"});
                run(m_impl->plain, restoredQuarter, 0.25, QStringLiteral("deblurred_quarter"));
            }
        } catch (const cv::Exception &) {
        }
    }

    // One marker per place. A place OpenCV's defaults read keeps that reading. Elsewhere, the
    // weaker passes must read the same ID on at least two different images (half size, restored
    // half, restored quarter) to make an automatic label; one image alone makes a suggestion, and
    // passes that disagree make nothing (no wrong IDs).
    std::vector<bool> used(candidates.size(), false);
    bool atBorder = false;
    bool blurredMarker = false; // a label whose edges blur widened: others may have been missed
    bool smallMarker = false;   // a whitelisted marker read too small to trust
    const double margin = m_config.borderMargin;
    auto addLabel = [&](int id, const aruco::Quad &quad, LabelStatus status, const QString &pass) {
        const std::optional<MarkerClass> cls = m_config.markers.classFor(id);
        Label label;
        label.frameId = result.frameId;
        label.markerId = id;
        label.classIndex = cls->classIndex;
        label.corners = toCorners(quad);
        label.box = boundingBox(label.corners);
        label.source = LabelSource::Aruco;
        label.status = status;
        label.pass = pass;
        result.labels.append(label);
        blurredMarker |= edgeWidth(gray, quad) > kBlurredLabelEdge * shortestSide(quad);
        if (label.box.left() < margin || label.box.top() < margin || label.box.right() > gray.cols - 1 - margin
            || label.box.bottom() > gray.rows - 1 - margin)
            atBorder = true;
    };
    std::vector<aruco::Quad> labelled;
    for (size_t i = 0; i < candidates.size(); ++i) {
        if (used[i])
            continue;
        std::vector<size_t> cluster{i};
        used[i] = true;
        for (size_t j = i + 1; j < candidates.size(); ++j)
            if (!used[j] && quadIou(candidates[i].quad, candidates[j].quad) >= 0.5) {
                cluster.push_back(j);
                used[j] = true;
            }
        const auto plainIt = std::find_if(cluster.begin(), cluster.end(), [&](size_t k) { return candidates[k].plain; });
        const Candidate &best = candidates[plainIt != cluster.end() ? *plainIt : cluster.front()];
        LabelStatus status = LabelStatus::Auto;
        QString pass = best.pass;
        if (plainIt == cluster.end()) {
            QSet<int> idsSeen;
            QSet<QString> passes;
            QSet<int> viewsSeen;
            for (size_t k : cluster) {
                idsSeen.insert(candidates[k].id);
                passes.insert(candidates[k].pass);
                viewsSeen.insert(candidates[k].view);
            }
            if (idsSeen.size() > 1)
                continue; // the passes disagree: not safe to label
            QStringList names(passes.cbegin(), passes.cend());
            names.sort();
            pass = names.join(u'+');
            if (viewsSeen.size() < 2) {
                status = LabelStatus::Suggested;
                // A second image agreeing by soft decoding (a different decoder on a different
                // image) makes the two the rule asks for.
                for (size_t v = 0; v < views.size() && status == LabelStatus::Suggested; ++v) {
                    if (viewsSeen.contains(int(v)) || (v == 0 && best.view == 0))
                        continue;
                    const aruco::CodeScore check = m_impl->scorer.score(*views[v].image, scaled(best.quad, views[v].scale));
                    if (softRead(check) && check.id == best.id) {
                        status = LabelStatus::Auto;
                        pass += u'+' + QLatin1String(views[v].soft);
                    }
                }
            }
        }
        labelled.push_back(best.quad); // a place some pass decoded is no unread square
        // Small reads: OpenCV reads spurious IDs off small blobs; below the smallest side a
        // read is kept only where its own code fits the cells clearly (and no other code does).
        if (shortestSide(best.quad) < m_config.minMarkerSide) {
            const aruco::CodeScore check = m_impl->scorer.score(gray, best.quad);
            const bool clear = shortestSide(best.quad) >= kSmallestReadable && check.id == best.id
                               && check.fit >= kSmallFit && check.margin >= kSmallMargin && check.borderDark >= kSoftBorder;
            if (!clear) {
                smallMarker |= best.plain && m_config.markers.allows(best.id); // there, but for a person to label
                continue;
            }
            pass += QStringLiteral("+checked_small"); // its own code fits clearly: see above
        }
        if (!m_config.markers.allows(best.id)) {
            if (best.plain)
                result.ignored.append({best.id, toCorners(best.quad)});
            continue; // a weak pass reading an ID outside the whitelist is a misread
        }
        addLabel(best.id, best.quad, status, pass);
    }

    // Soft decoding of the squares no pass decoded, on every image the passes looked at; the
    // same rule as above: the same whitelisted ID on two images labels, one image suggests. A
    // weaker fit of a whitelisted code is evidence of a marker the blur made unreadable.
    bool cutMarker = false;
    int hints = 0;
    // Constraining to the whitelist is what makes soft reads safe: a square of texture fits some
    // code of the dictionary about as well as a blurred marker, but rarely one of a few
    // whitelisted ones. With most of the dictionary allowed there is nothing to constrain to
    // (on a real outdoor photo with all 1024 IDs allowed, textures soft-read as IDs 0 and 1023).
    const bool constrained = m_config.markers.whitelist().size() * 8 <= aruco::dictionarySize(m_impl->dictionaryId);
    if (robust) {
        struct Place {
            aruco::Quad quad;
            QSet<int> ids;
            QSet<int> viewsRead;
            QStringList passes;
            bool foreign = false; // a clear read of a code outside the whitelist
            bool hinted = false;
        };
        std::vector<Place> places;
        for (const aruco::Quad &q : unread) {
            if (!plausibleSquare(q, kSmallestReadable) || overlapsAny(q, labelled))
                continue;
            if (std::any_of(places.cbegin(), places.cend(), [&](const Place &p) { return quadIou(p.quad, q) >= 0.5; }))
                continue;
            Place place{q, {}, {}, {}};
            for (size_t v = 0; v < views.size(); ++v) {
                const aruco::Quad inView = scaled(q, views[v].scale);
                if (shortestSide(inView) < kSmallestReadable / 2.0)
                    continue;
                const aruco::CodeScore read = m_impl->scorer.score(*views[v].image, inView, nullptr, kSoftBorder);
                const bool whitelisted = m_config.markers.allows(read.id);
                // Unconstrained, a read is a hint only where it would have been a clear soft read.
                place.hinted |= whitelisted && (constrained ? hint(read) : softRead(read));
                if (!softRead(read))
                    continue;
                if (!whitelisted) {
                    place.foreign = true;
                    continue;
                }
                place.ids.insert(read.id);
                place.viewsRead.insert(int(v));
                place.passes << QLatin1String(views[v].soft);
                place.quad = scaled(read.corners, 1.0 / views[v].scale);
            }
            places.push_back(place);
        }
        for (const Place &p : places) {
            if (constrained && p.ids.size() == 1 && !p.foreign) {
                addLabel(*p.ids.cbegin(), p.quad, p.viewsRead.size() >= 2 ? LabelStatus::Auto : LabelStatus::Suggested,
                         p.passes.join(u'+'));
                labelled.push_back(p.quad);
            } else if (p.hinted && !overlapsAny(p.quad, labelled)) {
                ++hints;
            }
        }
    }
    result.rejectedCandidates = hints;

    // A marker cut by the image border: OpenCV never sees it. A square of dark border, light
    // margin and a whitelisted code in its visible cells flags the frame: a person may label
    // the part or exclude the frame.
    if (robust) {
        // (Searching the restored image too found 2 more cut markers in 432 frames at twice the cost.)
        const std::vector<aruco::Quad> cutSquares = cutmarkers::findCutSquares(half, kSmallestReadable / 2.0);
        for (const aruco::Quad &halfSquare : cutSquares) {
            if (cutMarker)
                break;
            const aruco::Quad found = scaled(halfSquare, 2.0);
            if (overlapsAny(found, labelled))
                continue;
            // The completed square is a guess past the border: a few sizes around it.
            const cv::Point2f centre = (found[0] + found[1] + found[2] + found[3]) * 0.25f;
            for (const float grow : {1.0f, 0.92f, 1.08f}) {
                aruco::Quad square = found;
                for (cv::Point2f &p : square)
                    p = centre + (p - centre) * grow;
                std::vector<double> fits;
                const aruco::CodeScore read = m_impl->scorer.score(gray, square, &fits);
                double whitelistedFit = -2;
                for (size_t id = 0; id < fits.size(); ++id)
                    if (m_config.markers.allows(int(id)))
                        whitelistedFit = std::max(whitelistedFit, fits[id]);
                // Few cells are visible, so several codes may fit alike: enough that a
                // whitelisted code is among the best, on a square with a dark frame and a light
                // margin; or, with a clearly dark frame, that some code fits the visible cells
                // well (a cut marker of any ID is worth a look, to label or exclude).
                const bool cut = read.visibleBits >= kCutVisibleBits && read.visibleBits < m_impl->scorer.bitsPerMarker();
                if (cut && read.fit >= kCutFit
                    && ((whitelistedFit >= read.fit - 0.02 && read.borderDark >= kCutBorder) || read.borderDark >= kCutClearBorder)) {
                    cutMarker = true;
                    break;
                }
            }
        }
    }

    const bool suggestions = std::any_of(result.labels.cbegin(), result.labels.cend(),
                                         [](const Label &l) { return l.status == LabelStatus::Suggested; });
    const bool automatic = std::any_of(result.labels.cbegin(), result.labels.cend(),
                                       [](const Label &l) { return l.status == LabelStatus::Auto; });

    // A frame is flagged where there is evidence of a marker present and not labelled, or of an
    // uncertain label. Blur alone is no such evidence: a blurred frame whose markers were all
    // read is a hard example, the most valuable training image, and carries `blurred` only.
    // A frame too blurred to read anything proves nothing either way, so it is flagged.
    QStringList reasons;
    if (suggestions)
        reasons << QLatin1String(flag::UncertainMarker);
    if (result.rejectedCandidates > 0)
        reasons << QLatin1String(flag::RejectedCandidates);
    if (!automatic && frameBlurred)
        reasons << QLatin1String(flag::UnreadableBlur);
    if (atBorder)
        reasons << QLatin1String(flag::MarkerAtBorder);
    if (cutMarker)
        reasons << QLatin1String(flag::MarkerCut);
    if (smallMarker)
        reasons << QLatin1String(flag::SmallMarker);
    if (!automatic && !reasons.isEmpty())
        reasons.prepend(QLatin1String(flag::NoMarkerFound));
    if (!reasons.isEmpty())
        result.flags << QLatin1String(flag::NeedsReview) << reasons;
    if (frameBlurred || blurredMarker)
        result.flags << QLatin1String(flag::Blurred);
    if (!result.ignored.isEmpty())
        result.flags << QLatin1String(flag::IgnoredMarker);
    result.ok = true;
}

} // namespace markerlabel
