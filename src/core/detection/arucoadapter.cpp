#include "detection/arucoadapter.h"

#include <opencv2/core/version.hpp>

#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 7)
#define MARKERLABEL_ARUCO_DETECTOR 1
#include <opencv2/objdetect/aruco_detector.hpp>
#else
#define MARKERLABEL_ARUCO_DETECTOR 0
#include <opencv2/aruco.hpp>
#endif

#include <array>
#include <utility>

namespace markerlabel::aruco {

namespace {
struct NamedDictionary {
    const char *name;
    int id;
};
#define ML_DICT(n)                                                                                 \
    NamedDictionary                                                                                \
    {                                                                                              \
#n, cv::aruco::n                                                                           \
    }
const std::array knownDictionaries{
    ML_DICT(DICT_4X4_50),        ML_DICT(DICT_4X4_100),        ML_DICT(DICT_4X4_250),
    ML_DICT(DICT_4X4_1000),      ML_DICT(DICT_5X5_50),         ML_DICT(DICT_5X5_100),
    ML_DICT(DICT_5X5_250),       ML_DICT(DICT_5X5_1000),       ML_DICT(DICT_6X6_50),
    ML_DICT(DICT_6X6_100),       ML_DICT(DICT_6X6_250),        ML_DICT(DICT_6X6_1000),
    ML_DICT(DICT_7X7_50),        ML_DICT(DICT_7X7_100),        ML_DICT(DICT_7X7_250),
    ML_DICT(DICT_7X7_1000),      ML_DICT(DICT_ARUCO_ORIGINAL), ML_DICT(DICT_APRILTAG_16h5),
    ML_DICT(DICT_APRILTAG_25h9), ML_DICT(DICT_APRILTAG_36h10), ML_DICT(DICT_APRILTAG_36h11),
};
#undef ML_DICT

#if MARKERLABEL_ARUCO_DETECTOR
using DictionaryHandle = cv::aruco::Dictionary;
DictionaryHandle dictionary(int id)
{
    return cv::aruco::getPredefinedDictionary(id);
}
const cv::aruco::Dictionary &deref(const DictionaryHandle &d)
{
    return d;
}
#else
using DictionaryHandle = cv::Ptr<cv::aruco::Dictionary>;
DictionaryHandle dictionary(int id)
{
    return cv::aruco::getPredefinedDictionary(cv::aruco::PREDEFINED_DICTIONARY_NAME(id));
}
const cv::aruco::Dictionary &deref(const DictionaryHandle &d)
{
    return *d;
}
#endif

void applyTuning(cv::aruco::DetectorParameters &p, const DetectorTuning &t)
{
    p.adaptiveThreshWinSizeMin = t.adaptiveThreshWinSizeMin;
    p.adaptiveThreshWinSizeMax = t.adaptiveThreshWinSizeMax;
    p.adaptiveThreshWinSizeStep = t.adaptiveThreshWinSizeStep;
    p.minMarkerPerimeterRate = t.minMarkerPerimeterRate;
    p.polygonalApproxAccuracyRate = t.polygonalApproxAccuracyRate;
    p.errorCorrectionRate = t.errorCorrectionRate;
    p.cornerRefinementMethod =
        t.subpixCornerRefinement ? cv::aruco::CORNER_REFINE_SUBPIX : cv::aruco::CORNER_REFINE_NONE;
}
} // namespace

QStringList dictionaryNames()
{
    QStringList names;
    for (const NamedDictionary &d : knownDictionaries)
        names.append(QString::fromLatin1(d.name));
    return names;
}

std::optional<int> dictionaryId(const QString &name)
{
    for (const NamedDictionary &d : knownDictionaries)
        if (name.compare(QLatin1String(d.name), Qt::CaseInsensitive) == 0)
            return d.id;
    return std::nullopt;
}

int dictionarySize(int dictionaryId)
{
    return deref(dictionary(dictionaryId)).bytesList.rows;
}

int markerBits(int dictionaryId)
{
    return deref(dictionary(dictionaryId)).markerSize;
}

cv::Mat renderMarker(int dictionaryId, int id, int side)
{
    cv::Mat image;
#if MARKERLABEL_ARUCO_DETECTOR
    cv::aruco::generateImageMarker(dictionary(dictionaryId), id, side, image, 1);
#else
    cv::aruco::drawMarker(dictionary(dictionaryId), id, side, image, 1);
#endif
    return image;
}

QString openCvVersion()
{
    return QString::fromLatin1(CV_VERSION);
}

struct Detector::Impl {
#if MARKERLABEL_ARUCO_DETECTOR
    Impl(int dictionaryId, const DetectorTuning &tuning)
        : detector(dictionary(dictionaryId), makeParams(tuning))
    {}
    static cv::aruco::DetectorParameters makeParams(const DetectorTuning &tuning)
    {
        cv::aruco::DetectorParameters p;
        applyTuning(p, tuning);
        return p;
    }
    cv::aruco::ArucoDetector detector;
#else
    Impl(int dictionaryId, const DetectorTuning &tuning)
        : dict(dictionary(dictionaryId))
        , params(cv::aruco::DetectorParameters::create())
    {
        applyTuning(*params, tuning);
    }
    DictionaryHandle dict;
    cv::Ptr<cv::aruco::DetectorParameters> params;
#endif
};

Detector::Detector(int dictionaryId, const DetectorTuning &tuning)
    : m_impl(std::make_unique<Impl>(dictionaryId, tuning))
{}

Detector::~Detector() = default;

void Detector::detect(const cv::Mat &gray, std::vector<Quad> &corners, std::vector<int> &ids,
                      std::vector<Quad> &rejected) const
{
#if MARKERLABEL_ARUCO_DETECTOR
    m_impl->detector.detectMarkers(gray, corners, ids, rejected);
#else
    cv::aruco::detectMarkers(gray, m_impl->dict, corners, ids, m_impl->params, rejected);
#endif
}

} // namespace markerlabel::aruco
