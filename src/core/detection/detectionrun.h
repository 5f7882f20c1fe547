#pragma once

#include "detection/arucoadapter.h"
#include "detection/codescorer.h"
#include "detection/deblur.h"
#include "detection/detectorconfig.h"
#include "domain/records.h"

#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <vector>

namespace markerlabel {

// The detectors a FrameDetector owns, lent to one run. All are used read-only, so one set
// serves many threads.
struct DetectorParts {
    const aruco::Detector &plain;        // OpenCV's defaults less the 3 px window (tiny frames)
    const aruco::Detector &narrowWindow; // the 13 px window only
    const aruco::Detector &wideWindow;   // the 23 px window only
    const aruco::CodeScorer &scorer;
    int dictionaryId = 0;
};

// One frame through the detector, step by step: OpenCV's detector, the robust passes where they
// can help, one marker per place, soft decoding of the squares no pass read, markers cut by the
// border, and the flags. Fills `result`; may throw cv::Exception.
class DetectionRun
{
public:
    DetectionRun(const DetectorConfig &config, const DetectorParts &parts, const cv::Mat &gray,
                 FrameDetection &result);
    void run();

    struct Candidate {
        int id = 0;
        aruco::Quad quad;
        QString pass;
        bool plain = false; // found by OpenCV's detector on the full image
        int view = 0; // the image the pass read: two detectors on one image are one view of it
        bool blurred = false; // a plain read's edges are blurred (measured once, in plainPass)
    };
    // One image a pass looked at: full size, half size, restored half, restored quarter.
    struct View {
        const cv::Mat *image = nullptr;
        double scale = 1;
        const char *soft = ""; // the pass name of soft decoding on it
    };

private:
    void measure();
    void plainPass();
    void readFrame(std::vector<int> &ids, std::vector<aruco::Quad> &rejected,
                   std::vector<Candidate> &halfOnly);
    std::optional<aruco::Quad> readOnFrameAround(const aruco::Quad &quad, int id) const;
    void robustPasses();
    void runPass(const aruco::Detector &detector, const cv::Mat &image, double scale,
                 const QString &name, int view);
    void labelCandidates();
    void addPendingSuggestions();
    LabelStatus agreement(const std::vector<size_t> &cluster, const Candidate &best,
                          QString *pass) const;
    QString readsOnFrameRestored(const aruco::Quad &quad, int id, int view) const;
    // `blurred`: whether the quad's edges are blurred, where already measured.
    void addLabel(int id, const aruco::Quad &quad, LabelStatus status, const QString &pass,
                  std::optional<bool> blurred = std::nullopt);
    bool constrainedToWhitelist() const;
    bool decodedAt(const aruco::Quad &quad) const;
    // The frame as a whole, or a marker read in it, is blurred: what the `blurred` flag says.
    bool blurred() const { return m_frameBlurred || m_blurredMarker; }
    void findClippedSquares();
    void findRestoredSquares(const cv::Mat &image,
                             const std::vector<std::vector<cv::Point>> &outlines,
                             double toFull = 2.0);
    void softDecodeUnread();
    void findCutMarker();
    void findCoveredMarker();
    void findCoveredOnClearlyDark();
    // Whether a square on an image reads as a marker, with at least a ring separation and a
    // lead of the best code over the others (CodeScore::ringSeparation, ::margin).
    using Looks = bool (DetectionRun::*)(const cv::Mat &, const aruco::Quad &, double,
                                         double) const;
    void hintFittedOnRestored(const std::vector<aruco::Quad> &roughSquares, const char *reason,
                              Looks looks, double minMargin, double minRoughContrast);
    bool looksCut(const cv::Mat &image, const aruco::Quad &square, double ringSeparation,
                  double minMargin) const;
    bool looksCovered(const cv::Mat &image, const aruco::Quad &square, double ringSeparation,
                      double minMargin) const;
    void addHint(const char *reason, const aruco::Quad &quad);
    qsizetype hintCount(const char *reason) const;
    QStringList reviewReasons() const;
    void setFlags();

    const DetectorConfig &m_config;
    const DetectorParts &m_parts;
    const cv::Mat &m_gray;
    FrameDetection &m_result;
    cv::Mat m_half, m_restored, m_quarter, m_restoredQuarter;
    cv::Mat m_refocused;      // m_half with defocus undone, where the frame looks defocused
    int m_refocusedView = -1; // its index in m_views
    std::optional<deblur::MotionEstimate> m_motion; // the streak undone at half size, if any
    std::vector<aruco::Quad> m_plainQuads;
    std::vector<std::vector<cv::Point>> m_halfOutlines;     // dark regions of m_half (robust only)
    std::vector<std::vector<cv::Point>> m_restoredOutlines; // and of m_restored, where restored
    cv::Mat m_halfMean, m_restoredMean; // their local means, for outlines at other offsets
    std::vector<Candidate> m_candidates;
    std::vector<aruco::Quad> m_unread; // squares no pass decoded, full-size coordinates
    size_t m_firstClipped = std::numeric_limits<size_t>::max(); // m_unread's first clipped square
    std::vector<aruco::Quad> m_labelled;                        // places some pass decoded
    // Places of misreads (a weak pass's ID outside the set, a small read too unclear to keep):
    // no unread squares, but covered and cut markers are still looked for there.
    std::vector<aruco::Quad> m_misread;
    std::vector<aruco::Quad> m_clipped; // completed squares with a corner covered, fitted
    struct PendingSuggestion {
        int id = 0;
        aruco::Quad quad;
        QString pass;
        bool confirmed = false; // soft decoding read the place as `id` on two images
    };
    std::vector<PendingSuggestion> m_pendingSuggestions; // one image's reads, until soft decoding
    std::vector<View> m_views;
    bool m_robust = false;
    bool m_frameBlurred = false;
    bool m_readSharp = false; // OpenCV read markers of the set, none of them blurred
    int m_markerLike = 0;
    bool m_atBorder = false;
    bool m_blurredMarker = false; // a label whose edges blur widened: others may have been missed
};

} // namespace markerlabel
