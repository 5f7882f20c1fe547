#include "detection/framedetector.h"

#include "detection/arucoadapter.h"
#include "media/cvimage.h"

#include <QJsonArray>

#include <opencv2/imgproc.hpp>

#include <array>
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

double sharpnessOf(const cv::Mat &gray)
{
    cv::Mat laplacian;
    cv::Laplacian(gray, laplacian, CV_16S); // 16-bit holds any 3x3 Laplacian of 8-bit input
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

struct FrameDetector::Impl {
    Impl(int dictionaryId)
        : plain(dictionaryId, aruco::DetectorTuning{})
    {
    }
    aruco::Detector plain; // OpenCV's defaults: the paper's conventional method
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
    if (config.passes != QLatin1String("default")) {
        if (error)
            *error = QStringLiteral("unknown detector passes '%1' (known: default)").arg(config.passes);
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
    const cv::Mat &gray = decoded.pixels;
    result.width = gray.cols;
    result.height = gray.rows;
    result.sharpness = sharpnessOf(gray);
    result.signature = signatureOf(gray);

    std::vector<aruco::Quad> corners, rejected;
    std::vector<int> ids;
    try {
        m_impl->plain.detect(gray, corners, ids, rejected);
    } catch (const cv::Exception &e) {
        result.error = QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
        return result;
    }

    std::vector<aruco::Quad> accepted;
    bool atBorder = false;
    const double margin = m_config.borderMargin;
    for (size_t i = 0; i < ids.size(); ++i) {
        if (shortestSide(corners[i]) < m_config.minMarkerSide)
            continue; // too small to trust its ID
        const std::optional<MarkerClass> cls = m_config.markers.classFor(ids[i]);
        if (!cls) {
            result.ignored.append({ids[i], toCorners(corners[i])});
            continue;
        }
        Label label;
        label.frameId = frameId;
        label.markerId = ids[i];
        label.classIndex = cls->classIndex;
        label.corners = toCorners(corners[i]);
        label.box = boundingBox(label.corners);
        label.source = LabelSource::Aruco;
        label.status = LabelStatus::Auto;
        label.pass = QStringLiteral("default");
        result.labels.append(label);
        accepted.push_back(corners[i]);
        if (label.box.left() < margin || label.box.top() < margin || label.box.right() > gray.cols - 1 - margin
            || label.box.bottom() > gray.rows - 1 - margin)
            atBorder = true;
    }
    for (const aruco::Quad &q : rejected)
        if (isMarkerLike(gray, q, m_config.minMarkerSide) && !overlapsAny(q, corners))
            ++result.rejectedCandidates;

    QStringList reasons;
    if (result.labels.isEmpty())
        reasons << QLatin1String(flag::NoMarkerFound);
    if (result.rejectedCandidates > 0)
        reasons << QLatin1String(flag::RejectedCandidates);
    if (result.sharpness < m_config.lowSharpness)
        reasons << QLatin1String(flag::LowSharpness);
    if (atBorder)
        reasons << QLatin1String(flag::MarkerAtBorder);
    if (!reasons.isEmpty())
        result.flags << QLatin1String(flag::NeedsReview) << reasons;
    if (!result.ignored.isEmpty())
        result.flags << QLatin1String(flag::IgnoredMarker);
    result.ok = true;
    return result;
}

} // namespace markerlabel
