#pragma once

// The detector's stages and the evidence they hand on. Internal to src/core.
//
// Each stage is a function of what the stages before it produced, and returns (or adds to) the
// next piece of evidence; the order is the order of the types (docs/detection.md draws it):
//
//   measureFrame → FrameMeasures
//   readPlain(FrameMeasures) → PlainReads                          (OpenCV, frame and half image)
//   restore(FrameMeasures, PlainReads) → Restorations              (robust passes only)
//   labelCandidates(PlainReads, Restorations) → LabelBook          (one marker per place)
//   traceOutlines, collectUnread(…, LabelBook) → UnreadSquares     (squares no pass read)
//   softDecode(UnreadSquares, LabelBook)                           (labels, suggestions, hints)
//   findCutMarker, findCoveredMarker(…, LabelBook)                 (hints of hidden markers)
//   setFlags(LabelBook)                                            (the frame's flags)
//
// A LabelBook is the one value later stages add to: the frame's labels, hints and the places
// they take. Every tuned value comes from DetectionParams.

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

// What every stage reads and none writes.
struct StageContext {
    const DetectorConfig &config;
    const DetectionParams &params;
    const DetectorParts &parts;
    const cv::Mat &gray; // the frame, 8-bit grey
    // The whitelist is a small part of the dictionary (DetectionParams::soft.whitelistShare):
    // what makes soft reads safe, since a square of texture fits some code of a whole dictionary
    // about as well as a blurred marker but rarely one of a few whitelisted ones.
    bool constrained = false;
    bool on(const char *family) const { return params.on(family); }
    const MarkerSet &markers() const { return config.markers; }
};

// The images the passes look at, as indices into Restorations::views.
inline constexpr int kFullView = 0;
inline constexpr int kHalfView = 1;
inline constexpr int kRestoredHalfView = 2;
inline constexpr int kRestoredQuarterView = 3;

// One image a pass looked at, at `scale` of the frame.
struct View {
    cv::Mat image;
    double scale = 1;
    const char *soft = ""; // the pass name of soft decoding on it
};

// A marker some pass read.
struct Candidate {
    int id = 0;
    aruco::Quad quad; // frame coordinates
    QString pass;
    bool plain = false;   // found by OpenCV's detector on the full image
    int view = 0;         // the image the pass read: two detectors on one image are one view of it
    bool blurred = false; // a plain read's edges are blurred (measured once, in readPlain)
};

struct FrameMeasures {
    cv::Mat half; // the frame at half size (INTER_AREA), or the frame where too small to halve
    double sharpness = 0;
    QByteArray signature;
};
FrameMeasures measureFrame(const cv::Mat &gray);

struct PlainReads {
    std::vector<Candidate> candidates; // OpenCV's reads, then half-size reads the frame did not
    std::vector<aruco::Quad> quads;    // the frame's reads (candidates' plain ones)
    std::vector<aruco::Quad> rejected; // OpenCV's unread squares, frame coordinates
    int markerLike = 0;                // rejected squares with a marker's layout (robust only)
    bool readSharp = false;            // markers of the set read, none of them blurred
    bool frameBlurred = false;
};
PlainReads readPlain(const StageContext &ctx, const FrameMeasures &measures, bool robust);

// Whether the robust passes can help: nothing read, marker-like squares left, or blur.
bool robustPassesWanted(const StageContext &ctx, const FrameMeasures &m, const PlainReads &plain);

struct Restorations {
    std::vector<View>
        views;        // kFullView, then (robust) kHalfView, restored half, quarter, refocused
    cv::Mat quarter;  // the half image halved again, where made
    cv::Mat restored; // the half image with the streak undone
    cv::Mat restoredQuarter;
    cv::Mat refocused;      // the half image with defocus undone, where the frame looks defocused
    int refocusedView = -1; // its index in views
    std::optional<deblur::MotionEstimate> motion; // the streak undone at half size
    std::vector<Candidate> candidates;            // the passes' reads on the restored images
    std::vector<aruco::Quad> rejected;            // and their unread squares, frame coordinates
};
// Only the full view where `run` is false (the robust passes are not wanted).
Restorations restore(const StageContext &ctx, const FrameMeasures &m, const PlainReads &plain,
                     bool run);
// A read of a restored half image checked on the frame restored around it; the check's pass
// name, or empty where it fails or `view` is no restored half image.
QString checkOnFrameRestored(const StageContext &ctx, const Restorations &r,
                             const aruco::Quad &quad, int id, int view);

// The labels, hints and ignored markers of the frame as the stages add them, and the places
// they take.
class LabelBook
{
public:
    LabelBook(const StageContext &ctx, FrameDetection &result, bool frameBlurred);

    // `blurred`: whether the quad's edges are blurred, where already measured.
    void addLabel(int id, const aruco::Quad &quad, LabelStatus status, const QString &pass,
                  std::optional<bool> blurred = std::nullopt);
    void addHint(const char *reason, const aruco::Quad &quad);
    qsizetype hintCount(const char *reason) const;
    // Whether some pass read `quad`'s place, as a marker of the set or as a misread.
    bool decodedAt(const aruco::Quad &quad) const;
    bool labelledAt(const aruco::Quad &quad) const;
    // The frame as a whole, or a marker read in it, is blurred: what the `blurred` flag says.
    bool blurred() const { return m_frameBlurred || m_blurredMarker; }
    bool frameBlurred() const { return m_frameBlurred; }
    bool atBorder() const { return m_atBorder; }
    const FrameDetection &result() const { return m_result; }
    FrameDetection &result() { return m_result; }

    std::vector<aruco::Quad> labelled; // places some pass decoded
    // Places of misreads (a weak pass's ID outside the set, a small read too unclear to keep):
    // no unread squares, but covered and cut markers are still looked for there.
    std::vector<aruco::Quad> misread;
    struct PendingSuggestion {
        int id = 0;
        aruco::Quad quad;
        QString pass;
        bool confirmed = false; // soft decoding read the place as `id` on two images
    };
    std::vector<PendingSuggestion> pending; // one image's reads, until soft decoding
    // The pending suggestions soft decoding did not confirm, as suggestions.
    void addPendingSuggestions();

private:
    const StageContext &m_ctx;
    FrameDetection &m_result;
    bool m_frameBlurred = false;
    bool m_blurredMarker = false; // a label whose edges blur widened: others may have been missed
    bool m_atBorder = false;
};
// One marker per place: a place OpenCV read on the frame keeps that reading; elsewhere the
// passes must agree on two images (one image waits in `pending` for soft decoding).
void labelCandidates(const StageContext &ctx, const PlainReads &plain, const Restorations &r,
                     LabelBook &book);

// Dark regions of the half and restored half images, traced once for the searches below.
struct Outlines {
    cv::Mat halfMean, restoredMean;
    std::vector<std::vector<cv::Point>> half, restored;
};
Outlines traceOutlines(const FrameMeasures &m, const Restorations &r);

struct UnreadSquares {
    std::vector<aruco::Quad> squares; // frame coordinates, in the order soft decoding tries them
    // From this index on, squares may take over a place past squares_per_place (completed
    // squares: a place's rejected squares may be the marker's inner parts).
    size_t firstCompleted = std::numeric_limits<size_t>::max();
    std::vector<aruco::Quad> clipped; // completed squares with a covered corner, fitted
};
UnreadSquares collectUnread(const StageContext &ctx, const FrameMeasures &m,
                            const PlainReads &plain, const Restorations &r, const Outlines &o,
                            const LabelBook &book);
// Soft decoding of the unread squares on every view: the same whitelisted ID on two images
// labels, one image suggests; a weaker fit of a whitelisted code hints.
void softDecode(const StageContext &ctx, const Restorations &r, const UnreadSquares &unread,
                LabelBook &book);

// Hints of markers OpenCV cannot see: cut by the image border, or with a corner covered.
void findCutMarker(const StageContext &ctx, const FrameMeasures &m, const Restorations &r,
                   const Outlines &o, LabelBook &book);
void findCoveredMarker(const StageContext &ctx, const FrameMeasures &m, const Restorations &r,
                       const Outlines &o, const UnreadSquares &unread, LabelBook &book);

// Why the frame needs a person's look (empty: it does not).
QStringList reviewReasons(const StageContext &ctx, const LabelBook &book);
void setFlags(const StageContext &ctx, LabelBook &book);

} // namespace markerlabel
