#include "detection/framedetector.h"

#include "detection/arucoadapter.h"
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
// Edge widths, as a share of the marker's side, past which a marker counts as blurred: sharp demo
// and real markers measure up to 0.043 (0.30 of a DICT_ARUCO_ORIGINAL cell), blurred readable ones
// mostly more. A rejected square must be more blurred still (0.5 of a cell) to count as a missed
// marker: crisp distractors measure up to 0.06.
constexpr double kBlurredLabelEdge = 0.047;
constexpr double kBlurredCandidateEdge = 0.071;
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

bool isMarkerLike(const cv::Mat &gray, const aruco::Quad &q, int minSide)
{
    if (q.size() != 4 || shortestSide(q) < minSide)
        return false;
    std::vector<cv::Point2f> hull(q.begin(), q.end());
    if (!cv::isContourConvex(hull))
        return false;
    double longest = 0;
    for (int i = 0; i < 4; ++i)
        longest = std::max(longest, double(cv::norm(q[i] - q[(i + 1) % 4])));
    if (longest > 3.0 * shortestSide(q))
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

QJsonObject DetectorConfig::toJson() const
{
    return QJsonObject{{"markers", markers.toJson()},
                       {"min_marker_side", minMarkerSide},
                       {"low_sharpness", lowSharpness},
                       {"border_margin", borderMargin},
                       {"passes", passes},
                       {"opencv", aruco::openCvVersion()}};
}

std::optional<DetectorConfig> DetectorConfig::fromJson(const QJsonObject &json, QString *error)
{
    DetectorConfig c;
    const std::optional<MarkerSet> markers = MarkerSet::fromJson(json.value(QLatin1String("markers")).toObject(), error);
    if (!markers)
        return std::nullopt;
    c.markers = *markers;
    c.minMarkerSide = json.value(QLatin1String("min_marker_side")).toInt(c.minMarkerSide);
    c.lowSharpness = json.value(QLatin1String("low_sharpness")).toDouble(c.lowSharpness);
    c.borderMargin = json.value(QLatin1String("border_margin")).toInt(c.borderMargin);
    c.passes = json.value(QLatin1String("passes")).toString(c.passes);
    return c;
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
    Impl(int dictionaryId)
        : plain(dictionaryId, aruco::DetectorTuning{})
        , tuned(dictionaryId, blurTuning())
    {
    }
    aruco::Detector plain; // OpenCV's defaults: the paper's conventional method
    aruco::Detector tuned;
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
    std::vector<Candidate> candidates;
    for (size_t i = 0; i < ids.size(); ++i)
        candidates.push_back({ids[i], corners[i], QStringLiteral("default"), true});
    int markerLike = 0;
    for (const aruco::Quad &q : rejected)
        if (isMarkerLike(gray, q, m_config.minMarkerSide) && !overlapsAny(q, corners))
            ++markerLike;

    // Extra passes only where they can help: nothing found, marker-like squares left unread, or
    // a blurred frame.
    // (A frame too small to hold a marker at half size has nothing to gain from them.)
    const bool robust = m_config.passes == QLatin1String("robust") && std::min(gray.cols, gray.rows) >= 2 * m_config.minMarkerSide;
    if (robust && (ids.empty() || markerLike > 0 || result.sharpness < m_config.lowSharpness)) {
        int view = 0;
        auto run = [&](const aruco::Detector &detector, const cv::Mat &image, double scale, const QString &name) {
            std::vector<aruco::Quad> c, r;
            std::vector<int> found;
            try {
                detector.detect(image, c, found, r);
            } catch (const cv::Exception &) {
                return;
            }
            for (size_t i = 0; i < found.size(); ++i) {
                for (cv::Point2f &p : c[i])
                    p *= float(1.0 / scale);
                candidates.push_back({found[i], c[i], name, false, view});
            }
        };
        view = 1;
        run(m_impl->plain, half, 0.5, QStringLiteral("half"));
        run(m_impl->tuned, half, 0.5, QStringLiteral("tuned_half"));
        // Motion blur longer than a cell defeats thresholding at any scale; undo it instead: the
        // streak estimated from the cepstrum, removed by Wiener deconvolution at half and at
        // quarter size. The two restorations differ in sampling, noise and ringing, so a marker
        // both read is no artefact of one of them. (The lengths a little under the estimate read
        // best: the cepstrum's peak sits about a pixel beyond the streak.)
        try { // a failed restoration costs its passes, never the frame's other labels
            if (const std::optional<deblur::MotionEstimate> motion = deblur::estimateMotion(half, 2.5, 30.0)) {
                const cv::Mat restored = deblur::wienerDeconvolve(
                    half, blur::motionKernel(std::max(1.0, motion->length - 1.0), motion->angleDegrees), kNoiseToSignal);
                view = 2;
                run(m_impl->plain, restored, 0.5, QStringLiteral("deblurred_half"));
                run(m_impl->tuned, restored, 0.5, QStringLiteral("deblurred_tuned_half"));
                cv::Mat quarter;
                cv::resize(half, quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
                const cv::Mat restoredQuarter = deblur::wienerDeconvolve(
                    quarter, blur::motionKernel(std::max(1.0, motion->length / 2 - 1.5), motion->angleDegrees), kNoiseToSignal);
                view = 3;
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
    bool smallMarker = false;   // a whitelisted marker read below the smallest side to label
    const double margin = m_config.borderMargin;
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
            QSet<int> views;
            for (size_t k : cluster) {
                idsSeen.insert(candidates[k].id);
                passes.insert(candidates[k].pass);
                views.insert(candidates[k].view);
            }
            if (idsSeen.size() > 1)
                continue; // the passes disagree: not safe to label
            QStringList names(passes.cbegin(), passes.cend());
            names.sort();
            pass = names.join(u'+');
            if (views.size() < 2)
                status = LabelStatus::Suggested;
        }
        if (shortestSide(best.quad) < m_config.minMarkerSide) {
            smallMarker |= best.plain && m_config.markers.allows(best.id); // there, but for a person to label
            continue; // too small to trust its ID
        }
        const std::optional<MarkerClass> cls = m_config.markers.classFor(best.id);
        if (!cls) {
            if (best.plain)
                result.ignored.append({best.id, toCorners(best.quad)});
            continue; // a weak pass reading an ID outside the whitelist is a misread
        }
        Label label;
        label.frameId = result.frameId;
        label.markerId = best.id;
        label.classIndex = cls->classIndex;
        label.corners = toCorners(best.quad);
        label.box = boundingBox(label.corners);
        label.source = LabelSource::Aruco;
        label.status = status;
        label.pass = pass;
        result.labels.append(label);
        blurredMarker |= edgeWidth(gray, best.quad) > kBlurredLabelEdge * shortestSide(best.quad);
        if (label.box.left() < margin || label.box.top() < margin || label.box.right() > gray.cols - 1 - margin
            || label.box.bottom() > gray.rows - 1 - margin)
            atBorder = true;
    }
    std::vector<aruco::Quad> labelled;
    for (const Label &l : result.labels) {
        aruco::Quad q;
        for (const QPointF &p : l.corners)
            q.emplace_back(float(p.x()), float(p.y()));
        labelled.push_back(q);
    }
    // A crisp square OpenCV could not read is a distractor or another dictionary's marker; a
    // blurred one is probably a marker the blur made unreadable.
    for (const aruco::Quad &q : rejected)
        if (isMarkerLike(gray, q, m_config.minMarkerSide) && !overlapsAny(q, labelled)
            && edgeWidth(gray, q) > kBlurredCandidateEdge * shortestSide(q))
            ++result.rejectedCandidates;
    const bool suggestions = std::any_of(result.labels.cbegin(), result.labels.cend(),
                                         [](const Label &l) { return l.status == LabelStatus::Suggested; });
    const bool automatic = std::any_of(result.labels.cbegin(), result.labels.cend(),
                                       [](const Label &l) { return l.status == LabelStatus::Auto; });

    // A frame is flagged where a marker is probably present but not labelled. An empty, sharp
    // frame without anything marker-like is clean: probably there is nothing to label.
    QStringList reasons;
    if (suggestions)
        reasons << QLatin1String(flag::UncertainMarker);
    if (result.rejectedCandidates > 0)
        reasons << QLatin1String(flag::RejectedCandidates);
    if (result.sharpness < m_config.lowSharpness || blurredMarker)
        reasons << QLatin1String(flag::LowSharpness);
    if (atBorder)
        reasons << QLatin1String(flag::MarkerAtBorder);
    if (smallMarker)
        reasons << QLatin1String(flag::SmallMarker);
    if (!automatic && !reasons.isEmpty())
        reasons.prepend(QLatin1String(flag::NoMarkerFound));
    if (!reasons.isEmpty())
        result.flags << QLatin1String(flag::NeedsReview) << reasons;
    if (!result.ignored.isEmpty())
        result.flags << QLatin1String(flag::IgnoredMarker);
    result.ok = true;
}

} // namespace markerlabel
