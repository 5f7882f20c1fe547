#pragma once

// The one place that knows which OpenCV ArUco API is installed: the contrib module of 4.6
// (free functions, Ptr<Dictionary>) or objdetect's ArucoDetector of 4.7+. Internal to
// src/core; public headers do not include it.

#include <QString>
#include <QStringList>

#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace markerlabel::aruco {

using Quad = std::vector<cv::Point2f>;

// The detector parameters MarkerLabel sets; everything else keeps OpenCV's default.
struct DetectorTuning {
    int adaptiveThreshWinSizeMin = 3;
    int adaptiveThreshWinSizeMax = 23;
    int adaptiveThreshWinSizeStep = 10;
    double minMarkerPerimeterRate = 0.03;
    double polygonalApproxAccuracyRate = 0.03;
    double errorCorrectionRate = 0.6;
    bool subpixCornerRefinement = false;
};

// OpenCV's predefined dictionary names ("DICT_6X6_250", "DICT_ARUCO_ORIGINAL", ...).
QStringList dictionaryNames();
std::optional<int> dictionaryId(const QString &name);
int dictionarySize(int dictionaryId);
int markerBits(int dictionaryId); // inner cells per side (5 for DICT_ARUCO_ORIGINAL)

// Renders marker `id` as a (side x side) 8-bit image with a one-cell black border.
cv::Mat renderMarker(int dictionaryId, int id, int side);

QString openCvVersion();

class Detector
{
public:
    Detector(int dictionaryId, const DetectorTuning &tuning);
    ~Detector();
    Detector(const Detector &) = delete;
    Detector &operator=(const Detector &) = delete;

    // Not thread-safe: use one Detector per thread.
    void detect(const cv::Mat &gray, std::vector<Quad> &corners, std::vector<int> &ids,
                std::vector<Quad> &rejected) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

} // namespace markerlabel::aruco
