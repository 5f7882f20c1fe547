#pragma once

#include "detection/markerset.h"
#include "project/projectstore.h"

#include <QJsonObject>

#include <memory>

namespace cv {
class Mat;
}

namespace markerlabel {

// Dictionaries by OpenCV's names, without exposing OpenCV types.
QStringList dictionaryNames();
bool isKnownDictionary(const QString &name);
QList<int> allMarkerIds(const QString &dictionary); // 0 .. size-1, empty if unknown
QString openCvVersion();

// How auto-annotation runs; stored in the project and echoed in reports.
struct DetectorConfig {
    MarkerSet markers;
    int minMarkerSide = 20;      // px; below it a read is kept only where its code fits the cells clearly
    double lowSharpness = 60.0;  // variance of the Laplacian at half size below which the robust passes run
    int borderMargin = 8;        // px; a marker this close to the edge may be cut off
    // "robust": OpenCV's defaults, then (only where something looks missed) half-size, tuned and
    // deblurred passes and soft decoding that must agree on two images; "default": OpenCV's
    // defaults alone.
    QString passes = QStringLiteral("robust");

    QJsonObject toJson() const;
    static std::optional<DetectorConfig> fromJson(const QJsonObject &json, QString *error = nullptr);
};

// Detects markers on one image file. Thread-safe: detect() may run on many threads at once.
class FrameDetector
{
public:
    // Fails (returns nullptr and sets *error) for an unknown dictionary.
    static std::unique_ptr<FrameDetector> create(const DetectorConfig &config, QString *error);
    ~FrameDetector();

    const DetectorConfig &config() const { return m_config; }
    FrameDetection detectFile(qint64 frameId, const QString &path) const;
    // The same inside `region` of the image only (image coordinates, padded a little so a
    // marker's light margin is in); labels come back in the whole image's coordinates.
    FrameDetection detectRegion(const QString &path, const QRectF &region) const;

private:
    explicit FrameDetector(const DetectorConfig &config, int dictionaryId);
    void detectImage(const cv::Mat &gray, FrameDetection &result) const; // may throw cv::Exception
    struct Impl;
    DetectorConfig m_config;
    std::unique_ptr<Impl> m_impl;
};

} // namespace markerlabel
