#include "detection/framedetector.h"

#include "detection/arucoadapter.h"
#include "detection/codescorer.h"
#include "detection/detectionrun.h"
#include "media/cvimage.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace markerlabel {

QStringList dictionaryNames()
{
    return aruco::dictionaryNames();
}
bool isKnownDictionary(const QString &name)
{
    return aruco::dictionaryId(name).has_value();
}
QString openCvVersion()
{
    return aruco::openCvVersion();
}

QList<int> allMarkerIds(const QString &dictionary)
{
    QList<int> ids;
    if (const std::optional<int> id = aruco::dictionaryId(dictionary))
        for (int i = 0, n = aruco::dictionarySize(*id); i < n; ++i)
            ids.append(i);
    return ids;
}

struct FrameDetector::Impl {
    explicit Impl(int dictionary)
        : plain(dictionary, aruco::DetectorTuning{})
        , restored(dictionary, restoredTuning())
        , scorer(dictionary)
        , dictionaryId(dictionary)
    {}
    // A restored image rings: OpenCV's smallest thresholding window (3 px) traces the ringing
    // into many small contours, each a candidate to decode. Windows 13 and 23 only: camera-set
    // seeds 1-6 read the same markers (one less on the disc's image, and that frame flagged),
    // the restored images' passes a quarter faster.
    static aruco::DetectorTuning restoredTuning()
    {
        aruco::DetectorTuning t;
        t.adaptiveThreshWinSizeMin = 13;
        return t;
    }
    aruco::Detector plain;    // OpenCV's defaults: the paper's conventional method
    aruco::Detector restored; // for the restored images
    aruco::CodeScorer scorer;
    int dictionaryId = 0;
};

std::unique_ptr<FrameDetector> FrameDetector::create(const DetectorConfig &config, QString *error)
{
    const std::optional<int> dictionary = aruco::dictionaryId(config.markers.dictionary());
    if (!dictionary) {
        if (error)
            *error = QStringLiteral("unknown dictionary '%1' (known: %2)")
                         .arg(config.markers.dictionary(),
                              aruco::dictionaryNames().join(QStringLiteral(", ")));
        return nullptr;
    }
    if (config.passes != QLatin1String("default") && config.passes != QLatin1String("robust")) {
        if (error)
            *error = QStringLiteral("unknown detector passes '%1' (known: robust, default)")
                         .arg(config.passes);
        return nullptr;
    }
    return std::unique_ptr<FrameDetector>(new FrameDetector(config, *dictionary));
}

FrameDetector::FrameDetector(const DetectorConfig &config, int dictionaryId)
    : m_config(config)
    , m_impl(std::make_unique<Impl>(dictionaryId))
{}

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
        result.error =
            QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
    } catch (const std::exception &e) {
        result = FrameDetection{};
        result.frameId = frameId;
        result.error = QStringLiteral("detection failed: %1").arg(QString::fromLocal8Bit(e.what()));
    }
    return result;
}

FrameDetection FrameDetector::detectRegion(const QString &path, const QRectF &region) const
{
    DecodedImage decoded = decodeImage(path, true);
    if (decoded.pixels.empty()) {
        FrameDetection result;
        result.error = QStringLiteral("%1: %2").arg(path, decoded.error);
        return result;
    }
    return detectRegion(decoded.pixels, region);
}

FrameDetection FrameDetector::detectRegion(const cv::Mat &gray, const QRectF &region) const
{
    FrameDetection result;
    const double pad = std::max(
        32.0, 0.5 * std::max(region.width(), region.height())); // streaks reach past a marker
    const cv::Rect wanted(cvFloor(region.left() - pad), cvFloor(region.top() - pad),
                          cvCeil(region.width() + 2 * pad), cvCeil(region.height() + 2 * pad));
    const cv::Rect crop = wanted & cv::Rect(0, 0, gray.cols, gray.rows);
    if (crop.width < 8 || crop.height < 8) {
        result.error = QStringLiteral("the region lies outside the image");
        return result;
    }
    try {
        detectImage(gray(crop).clone(), result);
    } catch (const cv::Exception &e) {
        result = FrameDetection{};
        result.error =
            QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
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
    for (ReviewHint &h : result.hints)
        for (QPointF &c : h.corners)
            c += offset;
    result.width = gray.cols;
    result.height = gray.rows;
    return result;
}

void FrameDetector::detectImage(const cv::Mat &gray, FrameDetection &result) const
{
    const DetectorParts parts{m_impl->plain, m_impl->restored, m_impl->scorer,
                              m_impl->dictionaryId};
    DetectionRun(m_config, parts, gray, result).run();
}

} // namespace markerlabel
