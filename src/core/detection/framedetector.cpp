#include "detection/framedetector.h"

#include "detection/arucoadapter.h"
#include "detection/codescorer.h"
#include "detection/detectionrun.h"
#include "media/cvimage.h"
#include "media/pixelbudget.h"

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
        : plain(dictionary, windows(13, 23))
        , narrowWindow(dictionary, windows(13, 13))
        , wideWindow(dictionary, windows(23, 23))
        , scorer(dictionary)
        , dictionaryId(dictionary)
    {}
    // OpenCV's adaptive thresholding windows, from `smallest` to `largest` in steps of 10.
    static aruco::DetectorTuning windows(int smallest, int largest)
    {
        aruco::DetectorTuning t;
        t.adaptiveThreshWinSizeMin = smallest;
        t.adaptiveThreshWinSizeMax = largest;
        return t;
    }
    // A frame too small to halve: OpenCV's defaults less their smallest window (3 px), which
    // traces noise, texture and ringing into a quarter of detection's time. Without it OpenCV
    // reads no marker less and some more (a 3 px square near a marker's corner can push the
    // marker's own square out as "too close"): on 4,320 camera-set frames 5,431 markers instead
    // of 5,424 (fewer on 2 frames, more on 9), the same on the real photos and
    // chocclusion_original.jpg.
    aruco::Detector plain;
    // Every other image: the frame and the half image in the plain pass, the restored images in
    // the robust passes. The 13 px window only; what the 23 px window reads on an image, the
    // same window reads on the image at half size (the half image, the restored quarter).
    // (The 23 px window as well on the restored half images read 2 markers more of 2,863 on
    // camera-set seeds 1-12, for 8 % of robust annotate's instructions on the demo.)
    aruco::Detector narrowWindow;
    // The frame around a marker the plain pass read at half size only: the 23 px window.
    aruco::Detector wideWindow;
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

FrameDetection FrameDetector::detectFile(qint64 frameId, const QString &path,
                                         StageTimes *times) const
{
    FrameDetection result;
    result.frameId = frameId;
    // Large frames wait for their share of the process's pixels before they are decoded: memory
    // stays bounded however many workers run.
    DecodedImage decoded = decodeImage(path, true, kMaxImagePixels, &PixelBudget::shared());
    result.file = decoded.file;
    if (decoded.pixels.empty()) {
        result.error = decoded.error;
        return result;
    }
    // OpenCV reports odd inputs by throwing; one frame's failure must never end a whole run.
    try {
        detectImage(decoded.pixels, result, times);
    } catch (const cv::Exception &e) {
        result = FrameDetection{};
        result.frameId = frameId;
        result.file = decoded.file;
        result.error =
            QStringLiteral("detection failed: %1").arg(QString::fromStdString(e.msg).trimmed());
    } catch (const std::exception &e) {
        result = FrameDetection{};
        result.frameId = frameId;
        result.file = decoded.file;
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

void FrameDetector::detectImage(const cv::Mat &gray, FrameDetection &result,
                                StageTimes *times) const
{
    const DetectorParts parts{m_impl->plain, m_impl->narrowWindow, m_impl->wideWindow,
                              m_impl->scorer, m_impl->dictionaryId};
    runDetection(m_config, parts, gray, result, times);
}

} // namespace markerlabel
