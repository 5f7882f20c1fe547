#pragma once

#include "detection/detectorconfig.h"
#include "detection/stagetimes.h"
#include "domain/records.h"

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

// Detects markers on one image file. Thread-safe: detect() may run on many threads at once.
class FrameDetector
{
public:
    // Fails (returns nullptr and sets *error) for an unknown dictionary.
    static std::unique_ptr<FrameDetector> create(const DetectorConfig &config, QString *error);
    ~FrameDetector();

    const DetectorConfig &config() const { return m_config; }
    // `times`, where given, gets each stage's time added (one thread at a time per StageTimes).
    FrameDetection detectFile(qint64 frameId, const QString &path,
                              StageTimes *times = nullptr) const;
    // The same inside `region` of the image only (image coordinates, padded a little so a
    // marker's light margin is in); labels come back in the whole image's coordinates.
    FrameDetection detectRegion(const QString &path, const QRectF &region) const;
    // The same on an image already decoded to 8-bit grey (several regions of one frame).
    FrameDetection detectRegion(const cv::Mat &gray, const QRectF &region) const;

private:
    explicit FrameDetector(const DetectorConfig &config, int dictionaryId);
    // May throw cv::Exception.
    void detectImage(const cv::Mat &gray, FrameDetection &result,
                     StageTimes *times = nullptr) const;
    struct Impl;
    DetectorConfig m_config;
    std::unique_ptr<Impl> m_impl;
};

} // namespace markerlabel
