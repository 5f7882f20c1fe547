#include "detection/detectionrun.h"

#include "detection/blurmeasure.h"
#include "detection/cutmarkers.h"
#include "detection/deblur.h"
#include "detection/quadrefine.h"
#include "media/blur.h"

#include <QSet>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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
    // From the sum and the sum of squares: OpenCV's vectorised reductions take a third of
    // meanStdDev's time on 16-bit data, for the same variance.
    const double n = double(laplacian.total());
    const double mean = cv::sum(laplacian)[0] / n;
    return cv::norm(laplacian, cv::NORM_L2SQR) / n - mean * mean;
}

// From the half image: the same block means to a grey level, at a quarter of the reads.
QByteArray signatureOf(const cv::Mat &half)
{
    cv::Mat small;
    cv::resize(half, small, cv::Size(signatureSize.width(), signatureSize.height()), 0, 0,
               cv::INTER_AREA);
    return QByteArray(reinterpret_cast<const char *>(small.data), int(small.total()));
}

// A rejected quad may be a marker OpenCV could not read: large enough, convex, roughly square,
// and with a marker's layout once rectified: a dark border around a mix of dark and light cells.
// Edge width, as a share of the marker's side, past which a marker counts as blurred: sharp demo
// and real markers measure up to 0.043 (0.30 of a DICT_ARUCO_ORIGINAL cell), blurred readable ones
// mostly more.
constexpr double kBlurredLabelEdge = 0.047;
// Wiener's noise-to-signal ratio for the demo's and real cameras' noise: 0.003 rings, 0.03
// leaves too much blur (measured on the demo's motion-blurred frames).
constexpr double kNoiseToSignal = 0.01;
// The images the passes look at, in m_views' order: 0 full, 1 half, 2 restored half, 3 restored
// quarter, and where the frame looks defocused the disc's restoration (m_refocusedView).
constexpr int kHalfView = 1;
constexpr int kRestoredHalfView = 2;
constexpr int kRestoredQuarterView = 3;
// A frame counts as defocused, and gets a disc's deconvolution as well, from this isotropy of its
// cepstrum's dip (deblur::MotionEstimate; camera-set seeds 1-3: motion-blurred frames 0.07 and
// less in 9 of 10, at most 0.27; defocused ones from radius 4.5 up mostly 0.15-0.73), the disc's
// radius at half size this share of the dip's radius (seeds 1-6, seven markers missed under
// defocus: 0.45 read all seven, 0.35 and 0.55 fewer).
constexpr double kDefocusIsotropy = 0.15;
constexpr double kDefocusRadiusPerLength = 0.45;

// How wide, in image pixels, the black-white edges of the quad's square are: a sharp marker's
// edges are one or two pixels, blur widens them. Measured along both sides of the rectified square
// and the wider taken, because motion blur leaves edges parallel to the motion sharp.
double edgeWidth(const cv::Mat &gray, const aruco::Quad &q)
{
    constexpr int side = 64;
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0),
                                            cv::Point2f(side, side), cv::Point2f(0, side)};
    cv::Mat patch, gx, gy;
    cv::warpPerspective(gray, patch, cv::getPerspectiveTransform(q.data(), square.data()),
                        cv::Size(side, side), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::Sobel(patch, gx, CV_16S, 1, 0); // 8-bit in: whole numbers, |value| <= 4 * 255
    cv::Sobel(patch, gy, CV_16S, 0, 1);
    // The value nth_element would put at p of the way through |m|, from a histogram: every
    // value is a whole number below 1024.
    auto percentile = [](const cv::Mat &m, double p) {
        std::array<int, 1024> counts{};
        for (int y = 0; y < m.rows; ++y) {
            if (m.depth() == CV_8U) {
                for (const uchar *v = m.ptr<uchar>(y), *end = v + m.cols; v != end; ++v)
                    ++counts[*v];
            } else {
                for (const short *v = m.ptr<short>(y), *end = v + m.cols; v != end; ++v)
                    ++counts[std::abs(int(*v))];
            }
        }
        const qsizetype rank = qsizetype(p * double(m.total() - 1));
        qsizetype seen = 0;
        for (size_t value = 0; value < counts.size(); ++value)
            if ((seen += counts[value]) > rank)
                return double(value);
        return double(counts.size() - 1);
    };
    const double range = percentile(patch, 0.95) - percentile(patch, 0.05);
    const double steepest =
        std::min(percentile(gx, 0.98), percentile(gy, 0.98)) / 8.0; // Sobel gains 8
    if (range < 10 || steepest <= 0)
        return 1e9; // no contrast: as blurred as it gets
    return range / steepest * shortestSide(q) / side;
}

// Worth decoding at all: four corners, convex, the longest side at most three times the shortest.
// OpenCV's rejected squares may be foreshortened further than completed ones (3:1).
bool plausibleSquare(const aruco::Quad &q, double minSide)
{
    return quadrefine::plausibleSquare(q, minSide, 3.0);
}

bool isMarkerLike(const cv::Mat &gray, const aruco::Quad &q, int minSide)
{
    if (!plausibleSquare(q, minSide))
        return false;
    constexpr int cell = 4, cells = 7, side = cell * cells;
    const std::array<cv::Point2f, 4> square{cv::Point2f(0, 0), cv::Point2f(side, 0),
                                            cv::Point2f(side, side), cv::Point2f(0, side)};
    cv::Mat rectified, binary;
    cv::warpPerspective(gray, rectified, cv::getPerspectiveTransform(q.data(), square.data()),
                        cv::Size(side, side));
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
    return borderDark >= 0.75 * borderCells && innerDark >= 0.15 * innerCells &&
           innerDark <= 0.85 * innerCells;
}

bool overlapsAny(const aruco::Quad &q, const std::vector<aruco::Quad> &found)
{
    const cv::Rect2f box = cv::boundingRect(q);
    for (const aruco::Quad &f : found)
        if ((box & cv::Rect2f(cv::boundingRect(f))).area() > 0)
            return true;
    return false;
}

// `bounds` grown by `pad` on every side, cut to an image of `size`.
cv::Rect grownInside(const cv::Rect &bounds, int pad, cv::Size size)
{
    return cv::Rect(bounds.x - pad, bounds.y - pad, bounds.width + 2 * pad,
                    bounds.height + 2 * pad) &
           cv::Rect(cv::Point(), size);
}

cv::Rect2f boxOf(const aruco::Quad &q)
{
    return cv::boundingRect(q);
}

// The domain's box IoU, on the quads' bounding boxes.
double quadIou(const aruco::Quad &a, const aruco::Quad &b)
{
    const auto box = [](const aruco::Quad &q) {
        const cv::Rect2f r = boxOf(q);
        return QRectF(r.x, r.y, r.width, r.height);
    };
    return iou(box(a), box(b));
}

// Soft decoding (CodeScorer): the best code's correlation with the cell means, its lead over the
// best other ID of the whole dictionary, and the border's darkness against the light margin.
// (On camera-set seeds 1-3, squares on the photographs' textures fit some code of the 1024 with
// a median of 0.71, blurred markers 0.90; what tells them apart is that the best code is one of
// the 28 whitelisted ones: at fit 0.7 and margin 0.03, 82 frames with a missed marker against 5
// others.)
constexpr double kSoftFit = 0.80;
constexpr double kSoftMargin = 0.10;
constexpr double kSoftBorder = 0.45;
// Weaker, as evidence of a missed marker only (flag, no label).
constexpr double kHintFit = 0.70;
constexpr double kHintMargin = 0.03;
// On a blurred frame a marker's cells fit several codes alike, so the whitelisted one need not
// lead: enough that it fits this well, within kBlurredHintLead of the best code of the whole
// dictionary, inside a dark border (tuning seeds 1-12: 4 of the 17 unflagged frames whose missed
// marker has a square flagged, none of 896 frames without a miss; fit 0.72: 5 and 1; held-out
// 101-803 and fresh 901-1003, scored once: 3 more with a miss, none without).
constexpr double kBlurredHintFit = 0.75;
constexpr double kBlurredHintLead = 0.02;
constexpr double kBlurredHintBorder = 0.55;
// Below the smallest side, a plain read is kept only with a clear fit of its own code.
constexpr double kSmallFit = 0.85;
constexpr double kSmallMargin = 0.15; // DICT_ARUCO_ORIGINAL: a perfect read leads by about 0.2
constexpr int kSmallestReadable = 10;
// Squares soft decoding scores at one place that reads nothing. Since the plain pass reads the
// frame with the 13 px window only, the 23 px window's square no longer comes first at a small
// blurred marker; three squares flag the real-photo ladders' defocused 24 px marker again
// (held-out 101-1203: 3 more frames with a miss flagged, 7 more without; none over 10 %).
constexpr int kSquaresPerPlace = 3;
// A square cut by the border (camera-set seeds 1-3: about 36 frames with a cut marker, 3 without).
constexpr int kCutVisibleBits = 6;
constexpr double kCutFit = 0.85;
constexpr double kCutBorder = 0.6;
constexpr double kCutClearBorder = 0.7;
// The square's outline against its margin, in grey levels (quadrefine::edgeContrast), and the
// rings' separation (CodeScore::ringSeparation). Camera-set seeds 1-3: cut markers found 51 and
// up, squares of texture 0-145 (half of them under 40); separation 0.53 and up on all but two
// cut markers, under 0.3 on 8 of 12 texture squares. Once squares were also completed along the
// slanted sides, windows in a brick wall passed at 0.51-0.59; at 0.6 every frame 0.45 flagged
// for a cut marker stays flagged (two for another reason). (30: on tuning seeds 1-12 one more
// frame with a cut marker flagged, none without one; on held-out seeds 101-803 none more with
// one, two without: left at 40.)
constexpr double kCutEdgeContrast = 40;
// A rough square on the restored image is fitted only from this contrast up (seeds 1-6: every
// cut marker found there starts above it; fitting them all cost 9 % of the robust passes' time).
constexpr double kCutRoughContrast = 30;
// The same on the frame itself, where squares are completed in more ways (one corner inside:
// each hidden side's length guessed apart). Seeds 1-6: one frame with a cut marker lost (of
// 255), robust passes 2.83-2.94x -> 2.70-2.81x the single pass.
constexpr double kCutRoughFullContrast = 20;
constexpr double kCutRingSeparation = 0.6;
// On the restored half image ringing brightens the border cells next to the margin and darkens
// the margin: its cut squares separate less (seeds 1-6: at 0.3, 8 more frames with a cut marker
// flagged, 7 without; 0.45: 5 and 4; held-out 101-803: 20 and 17 in all).
constexpr double kCutRestoredRingSeparation = 0.3;
// A cut marker shows light and dark cells among its visible ones; a flat dark region at the
// border (a shadow, a window) fits some code by chance when only a few cells are inside.
// (Seeds 1-6, with the border's three-corner outlines searched too: at 0.5, 80 -> 56 frames
// flagged without a miss, one frame with a cut marker lost; flat from 0.5 to 0.7.)
constexpr double kCutInnerSpread = 0.5;
// On a blurred frame the visible cells of a cut marker fit several codes alike, or none well:
// a strong outline, every visible border cell darker than every margin cell, and light and dark
// cells inside are enough (tuning seeds 1-12: 4 more frames with a cut marker flagged, 3 more
// without a miss; held-out 101-803, scored once: 10 and 10; fresh 901-1003: 2 and 0).
constexpr double kBlurredCutEdgeContrast = 80;
constexpr double kBlurredCutBorder = 0.5;
constexpr double kBlurredCutInnerSpread = 1.5;
// On any frame, a clearly printed frame around light and dark cells: a sharp outline, a border
// far darker than the margin, rings cleanly apart. Where only one corner is inside and a side
// runs far past the border (camera-set seed 1201, CAM_0086: a 166 px marker, a third of one side
// inside), no completed square matches the hidden corners, so no code fits the visible cells,
// but the frame is plain to see. (Set on that frame; tuning seeds 1-12: no frame flagged more or
// less, even at 0.7, 0.7 and 40; the held-out groups 101-1203, scored once: 2 more frames with a
// missed marker flagged, none without.)
constexpr double kClearFrameBorder = 0.8;
constexpr double kClearFrameRingSeparation = 0.85;
constexpr double kClearFrameEdgeContrast = 80;
// A dark region of the restored half image is fitted only from this outline contrast up.
constexpr double kRestoredRoughContrast = 30;
// A completed square with a covered corner is fitted only where its outline has some contrast.
constexpr double kClippedEdgeContrast = 10;
// Clearly dark: this far below the local mean (grey levels), where the outlines that find
// squares take 7.
constexpr double kClearlyDarkBy = 30;
// A clearly dark square on a covered marker has a strong edge already before the fit, and the
// fits are that search's cost: on the frame it fits from this contrast up, on the restored half
// image from the next (at gates of 10 and 30 the search took twice the time; on seeds 1-1203 no
// hint changes from 10 up to 40 on the frame and from 30 up to 45 on the restored image).
constexpr double kClearlyDarkRoughContrast = 30;
constexpr double kClearlyDarkRestoredRoughContrast = 45;

aruco::Quad scaled(const aruco::Quad &q, double factor)
{
    aruco::Quad out = q;
    for (cv::Point2f &p : out)
        p *= float(factor);
    return out;
}

// What may cover corner `k` of `square` (the camera set's covers reach 0.35-0.6 along its sides
// and about half way to its centre; the border cells they cut into count as covered), with the
// margin past the corner.
std::vector<cv::Point2f> cornerCover(const aruco::Quad &square, int k)
{
    const cv::Point2f a = square[size_t(k)], b = square[size_t((k + 1) % 4)],
                      d = square[size_t((k + 3) % 4)];
    const cv::Point2f centre = (square[0] + square[1] + square[2] + square[3]) * 0.25f;
    return {a + (b - a) * 0.75f, a + (centre - a) * 0.6f, a + (d - a) * 0.75f,
            a + (a - centre) * 0.5f};
}

bool softRead(const aruco::CodeScore &s)
{
    return s.id >= 0 && s.fit >= kSoftFit && s.margin >= kSoftMargin && s.borderDark >= kSoftBorder;
}

bool hint(const aruco::CodeScore &s)
{
    return s.id >= 0 && s.fit >= kHintFit && s.margin >= kHintMargin && s.borderDark >= kSoftBorder;
}

// The best fit of a code of the set, from CodeScorer's fit per ID (-2 if none).
double bestAllowedFit(const std::vector<double> &fitPerId, const MarkerSet &markers)
{
    double best = -2;
    for (size_t id = 0; id < fitPerId.size(); ++id)
        if (markers.allows(int(id)))
            best = std::max(best, fitPerId[id]);
    return best;
}

// `fitPerId` as CodeScorer gave it with `s` (filled whenever it compared the codes).
bool blurredHint(const aruco::CodeScore &s, const std::vector<double> &fitPerId,
                 const MarkerSet &markers)
{
    if (s.id < 0 || s.borderDark < kBlurredHintBorder)
        return false;
    const double allowedFit = bestAllowedFit(fitPerId, markers);
    return allowedFit >= kBlurredHintFit && allowedFit >= s.fit - kBlurredHintLead;
}
} // namespace

DetectionRun::DetectionRun(const DetectorConfig &config, const DetectorParts &parts,
                           const cv::Mat &gray, FrameDetection &result)
    : m_config(config)
    , m_parts(parts)
    , m_gray(gray)
    , m_result(result)
{}

void DetectionRun::run()
{
    // Extra passes only where they can help: nothing found, marker-like squares left unread, or
    // a blurred frame. (A frame too small to hold a marker at half size has nothing to gain.)
    m_robust = m_config.passes == QLatin1String("robust") &&
               std::min(m_gray.cols, m_gray.rows) >= 2 * kSmallestReadable * 2;
    measure();
    plainPass();
    if (m_robust && (m_plainQuads.empty() || m_markerLike > 0 ||
                     m_result.sharpness < m_config.lowSharpness || m_frameBlurred))
        robustPasses();
    labelCandidates();
    if (!m_robust) {
        addPendingSuggestions(); // (half-size reads the frame did not confirm)
    } else {
        m_halfMean = quadrefine::localMean(m_half);
        m_halfOutlines = quadrefine::darkOutlines(m_half, m_halfMean, quadrefine::kOpenCvDarkerBy);
        if (!m_restored.empty()) {
            m_restoredMean = quadrefine::localMean(m_restored);
            m_restoredOutlines =
                quadrefine::darkOutlines(m_restored, m_restoredMean, quadrefine::kOpenCvDarkerBy);
        }
        if (constrainedToWhitelist()) // completed squares on texture fit some code of 1024
            findClippedSquares();
        // Restoring a sharp frame makes textures ring into squares; only a blurred one's
        // restored dark regions are worth fitting.
        if (blurred()) {
            findRestoredSquares(m_restored, m_restoredOutlines);
            if (!m_refocused.empty())
                findRestoredSquares(m_refocused, quadrefine::darkOutlines(m_refocused));
            // The restored quarter as well, where a long streak leaves less ringing (tuning
            // seeds 1-12: 3 more frames with a missed marker flagged, 2 markers more read, none
            // more flagged without a miss; held-out 101-803 and fresh 901-1003, scored once: 6
            // more flagged, 2 more read, 1 more flagged without a miss).
            if (!m_restoredQuarter.empty())
                findRestoredSquares(m_restoredQuarter, quadrefine::darkOutlines(m_restoredQuarter),
                                    4.0);
        }
        softDecodeUnread();
        findCutMarker();
        findCoveredMarker();
    }
    setFlags();
    m_result.ok = true;
}

void DetectionRun::measure()
{
    m_result.width = m_gray.cols;
    m_result.height = m_gray.rows;
    // Half size serves the sharpness score and the robust passes.
    if (m_gray.cols >= 4 && m_gray.rows >= 4)
        cv::resize(m_gray, m_half, cv::Size(), 0.5, 0.5,
                   cv::INTER_AREA); // downscaling shortens blur
    else
        m_half = m_gray;
    m_result.sharpness = sharpnessOf(m_half);
    m_result.signature = signatureOf(m_half);
}

// OpenCV on the frame with its 13 px window, and on the half image with the same window, which
// there sees what a 26 px one sees on the frame. Together they read what the 13 and 23 px windows
// read on the frame, and more, in 0.7 of the time (camera-set seeds 1-6, in Python's OpenCV:
// 1,137 of 1,811 markers against 1,114, no misread more of a whitelisted ID). A marker read at
// half size only is read again on the frame around it with the 23 px window, and that read, at
// the frame's resolution, is the label; where that fails, the half image's read is a weak
// pass's read (labelCandidates).
void DetectionRun::readFrame(std::vector<int> &ids, std::vector<aruco::Quad> &rejected,
                             std::vector<Candidate> &halfOnly)
{
    if (std::min(m_half.cols, m_half.rows) < 2 * kSmallestReadable) {
        m_parts.plain.detect(m_gray, m_plainQuads, ids, rejected); // too small to halve
        return;
    }
    m_parts.narrowWindow.detect(m_gray, m_plainQuads, ids, rejected);
    std::vector<aruco::Quad> halfQuads, halfRejected;
    std::vector<int> halfIds;
    m_parts.narrowWindow.detect(m_half, halfQuads, halfIds, halfRejected);
    const std::vector<aruco::Quad> frameQuads = m_plainQuads;
    for (size_t i = 0; i < halfIds.size(); ++i) {
        const aruco::Quad quad = scaled(halfQuads[i], 2.0);
        if (overlapsAny(quad, frameQuads))
            continue;
        if (const std::optional<aruco::Quad> read = readOnFrameAround(quad, halfIds[i])) {
            m_plainQuads.push_back(*read);
            ids.push_back(halfIds[i]);
        } else {
            halfOnly.push_back({halfIds[i], quad, QStringLiteral("half"), false, kHalfView});
        }
    }
    // The 23 px window's unread squares, which the frame no longer gives, from the half image.
    for (const aruco::Quad &q : halfRejected)
        rejected.push_back(scaled(q, 2.0));
}

// OpenCV's read of `id` on the frame around `quad`, with the window the frame was not read with.
std::optional<aruco::Quad> DetectionRun::readOnFrameAround(const aruco::Quad &quad, int id) const
{
    const cv::Rect bounds = cv::boundingRect(quad);
    // The light margin, and half the window beyond it (OpenCV also drops a square within 3 px
    // of the image's edge).
    const cv::Rect roi =
        grownInside(bounds, std::max(bounds.width, bounds.height) / 4 + 12, m_gray.size());
    if (roi.width < 16 || roi.height < 16)
        return std::nullopt;
    std::vector<aruco::Quad> found, rejected;
    std::vector<int> ids;
    m_parts.wideWindow.detect(m_gray(roi), found, ids, rejected);
    for (size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != id)
            continue;
        aruco::Quad read = found[i];
        for (cv::Point2f &p : read)
            p += cv::Point2f(float(roi.x), float(roi.y));
        if (quadIou(read, quad) >= 0.5)
            return read;
    }
    return std::nullopt;
}

void DetectionRun::plainPass()
{
    std::vector<aruco::Quad> rejected;
    std::vector<int> ids;
    std::vector<Candidate> halfOnly;
    readFrame(ids, rejected, halfOnly);
    // Blur: where OpenCV read markers, their own edges tell (cheap, and about the markers, not
    // the background); where it read none, the whole frame's directional blur.
    // (Only markers of the set count: a foreign marker says nothing about the frame's labels.)
    bool plainBlurred = false, anyAllowed = false;
    std::vector<bool> blurredRead(ids.size(), false);
    for (size_t i = 0; i < ids.size(); ++i)
        if (m_config.markers.allows(ids[i])) {
            anyAllowed = true;
            blurredRead[i] = edgeWidth(m_gray, m_plainQuads[i]) >
                             kBlurredLabelEdge * shortestSide(m_plainQuads[i]);
            plainBlurred |= blurredRead[i];
        }
    m_readSharp = anyAllowed && !plainBlurred;
    m_frameBlurred = anyAllowed ? plainBlurred : blurmeasure::blurredFrame(m_half);
    for (size_t i = 0; i < ids.size(); ++i)
        m_candidates.push_back(
            {ids[i], m_plainQuads[i], QStringLiteral("default"), true, 0, blurredRead[i]});
    m_candidates.insert(m_candidates.end(), halfOnly.begin(), halfOnly.end());
    if (m_robust) // (what decides whether the robust passes run)
        for (const aruco::Quad &q : rejected)
            if (isMarkerLike(m_gray, q, kSmallestReadable) && !overlapsAny(q, m_plainQuads))
                ++m_markerLike;
    // Squares no pass could decode, in full-size coordinates: soft decoding's candidates.
    m_unread = rejected;
    m_views = {{&m_gray, 1.0, "soft_full"}};
}

void DetectionRun::runPass(const aruco::Detector &detector, const cv::Mat &image, double scale,
                           const QString &name, int view)
{
    std::vector<aruco::Quad> c, r;
    std::vector<int> found;
    try {
        detector.detect(image, c, found, r);
    } catch (const cv::Exception &) {
        return;
    }
    for (size_t i = 0; i < found.size(); ++i)
        m_candidates.push_back({found[i], scaled(c[i], 1.0 / scale), name, false, view});
    for (const aruco::Quad &q : r)
        m_unread.push_back(scaled(q, 1.0 / scale));
}

void DetectionRun::robustPasses()
{
    m_views.push_back({&m_half, 0.5, "soft_half"});
    // The plain pass read the half image with the 13 px window (a frame big enough for these
    // passes is big enough for that); its reads there are candidates already. (The 23 px window
    // as well, once here, read 2 markers more of 2,863 on camera-set seeds 1-12, for 4 % of
    // robust annotate's instructions on the demo: dropped.)
    // A frame whose reads are sharp, and sharp as a whole, has no blur to undo: its restorations
    // only ring its textures into squares. Where nothing was read the whole frame's measures may
    // miss a blurred marker on a plain scene, so such a frame is restored unless nothing in it
    // looks like a marker either. Camera-set seeds 1-6: the same blurred reads, one flag fewer
    // on a frame without a miss; held-out 101-803: 9 such flags fewer, blurred recall the same
    // but on 201-203 (0.917 -> 0.915); the robust passes 11 % faster.
    const bool nothingToRead = m_plainQuads.empty() && m_markerLike == 0 && !m_frameBlurred;
    if ((m_readSharp || nothingToRead) && m_result.sharpness >= m_config.lowSharpness)
        return;
    // Motion blur longer than a cell defeats thresholding at any scale; undo it instead: the
    // streak estimated from the cepstrum, removed by Wiener deconvolution at half and at
    // quarter size. The two restorations differ in sampling, noise and ringing, so a marker
    // both read is no artefact of one of them. (The lengths a little under the estimate read
    // best: the cepstrum's peak sits about a pixel beyond the streak.)
    try { // a failed restoration costs its passes, never the frame's other labels
        const std::optional<deblur::MotionEstimate> motion =
            deblur::estimateMotion(m_half, 2.5, 30.0);
        if (!motion)
            return;
        m_motion = motion;
        const cv::Mat streak =
            blur::motionKernel(std::max(1.0, motion->length - 1.0), motion->angleDegrees);
        // Defocus blurs every direction alike: the streak's deconvolution leaves it, a disc's
        // undoes it (the cepstrum's ring sits at about the disc's diameter).
        const bool defocused = motion->isotropy >= kDefocusIsotropy && m_frameBlurred;
        const cv::Mat disc =
            defocused ? blur::defocusKernel(kDefocusRadiusPerLength * motion->length) : cv::Mat();
        const deblur::WienerRestorer halfRestorer(
            m_half, std::max({streak.cols, streak.rows, disc.cols, disc.rows}));
        m_restored = halfRestorer.deconvolve(streak, kNoiseToSignal);
        m_views.push_back({&m_restored, 0.5, "soft_deblurred_half"});
        runPass(m_parts.narrowWindow, m_restored, 0.5, QStringLiteral("deblurred_half"),
                kRestoredHalfView);
        cv::resize(m_half, m_quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        m_restoredQuarter = deblur::wienerDeconvolve(
            m_quarter,
            blur::motionKernel(std::max(1.0, motion->length / 2 - 1.5), motion->angleDegrees),
            kNoiseToSignal);
        m_views.push_back({&m_restoredQuarter, 0.25, "soft_deblurred_quarter"});
        runPass(m_parts.narrowWindow, m_restoredQuarter, 0.25, QStringLiteral("deblurred_quarter"),
                kRestoredQuarterView);
        if (defocused) {
            m_refocused = halfRestorer.deconvolve(disc, kNoiseToSignal);
            m_refocusedView = int(m_views.size());
            m_views.push_back({&m_refocused, 0.5, "soft_refocused_half"});
            runPass(m_parts.narrowWindow, m_refocused, 0.5, QStringLiteral("refocused_half"),
                    m_refocusedView);
        }
    } catch (const cv::Exception &) {
    }
}

void DetectionRun::addLabel(int id, const aruco::Quad &quad, LabelStatus status,
                            const QString &pass, std::optional<bool> blurred)
{
    const std::optional<MarkerClass> cls = m_config.markers.classFor(id);
    Label label;
    label.frameId = m_result.frameId;
    label.markerId = id;
    label.classIndex = cls->classIndex;
    label.corners = toCorners(quad);
    label.box = boundingBox(label.corners);
    label.source = LabelSource::Aruco;
    label.status = status;
    label.pass = pass;
    m_result.labels.append(label);
    m_blurredMarker |=
        blurred ? *blurred : edgeWidth(m_gray, quad) > kBlurredLabelEdge * shortestSide(quad);
    const double margin = m_config.borderMargin;
    if (label.box.left() < margin || label.box.top() < margin ||
        label.box.right() > m_gray.cols - 1 - margin ||
        label.box.bottom() > m_gray.rows - 1 - margin)
        m_atBorder = true;
}

// For a place no plain read covers: the weaker passes must read the same ID on at least two
// different images (half size, restored half, restored quarter) to make an automatic label; one
// image alone makes a suggestion; passes that disagree make nothing (Rejected: no wrong IDs).
LabelStatus DetectionRun::agreement(const std::vector<size_t> &cluster, const Candidate &best,
                                    QString *pass) const
{
    QSet<int> idsSeen;
    QSet<QString> passes;
    QSet<int> viewsSeen;
    for (size_t k : cluster) {
        idsSeen.insert(m_candidates[k].id);
        passes.insert(m_candidates[k].pass);
        viewsSeen.insert(m_candidates[k].view);
    }
    if (idsSeen.size() > 1)
        return LabelStatus::Rejected; // the passes disagree: not safe to label
    QStringList names(passes.cbegin(), passes.cend());
    names.sort();
    *pass = names.join(u'+');
    if (viewsSeen.size() >= 2)
        return LabelStatus::Auto;
    // A second image agreeing by soft decoding (a different decoder on a different image)
    // makes the two the rule asks for.
    for (size_t v = 0; v < m_views.size(); ++v) {
        if (viewsSeen.contains(int(v)) || (v == 0 && best.view == 0))
            continue;
        const aruco::CodeScore check =
            m_parts.scorer.score(*m_views[v].image, scaled(best.quad, m_views[v].scale));
        if (softRead(check) && check.id == best.id) {
            *pass += u'+' + QLatin1String(m_views[v].soft);
            return LabelStatus::Auto;
        }
    }
    if (const QString check = readsOnFrameRestored(best.quad, best.id, best.view);
        !check.isEmpty()) {
        *pass += u'+' + check;
        return LabelStatus::Auto;
    }
    return LabelStatus::Suggested;
}

// A read of a restored half image checked on the frame itself, restored at full size around
// the marker only (restoring the whole frame would cost four half images): other sampling,
// other noise and ringing, so a second image, whose cells must soft-read as `id` clearly.
// Camera-set seeds 501-503: blurred recall 0.769 -> 0.877, still 0 wrong. Returns the pass name
// of that check, empty where `view` is no restored half image or the check fails.
QString DetectionRun::readsOnFrameRestored(const aruco::Quad &quad, int id, int view) const
{
    if (!m_motion || (view != kRestoredHalfView && view != m_refocusedView))
        return {};
    // The half image's kernel at twice the size: the streak less the cepstrum's overshoot (a
    // pixel there, two here), or the disc.
    const bool streak = view == kRestoredHalfView;
    const double length = std::max(1.0, 2 * m_motion->length - 2.0);
    const cv::Mat kernel =
        streak ? blur::motionKernel(length, m_motion->angleDegrees)
               : blur::defocusKernel(2 * kDefocusRadiusPerLength * m_motion->length);
    const double reach = 2 * (streak ? length : kernel.cols); // twice the kernel, for ringing
    const cv::Rect bounds = cv::boundingRect(quad);
    const cv::Rect roi = grownInside(
        bounds, int(std::max(0.5 * std::max(bounds.width, bounds.height), reach)), m_gray.size());
    if (roi.width < 16 || roi.height < 16)
        return {};
    const cv::Mat restored = deblur::wienerDeconvolve(m_gray(roi), kernel, kNoiseToSignal);
    aruco::Quad local = quad;
    for (cv::Point2f &p : local)
        p -= cv::Point2f(float(roi.x), float(roi.y));
    const aruco::CodeScore check = m_parts.scorer.score(restored, local);
    if (!softRead(check) || check.id != id)
        return {};
    return streak ? QStringLiteral("soft_deblurred_full") : QStringLiteral("soft_refocused_full");
}

// One marker per place. A place OpenCV read on the frame keeps that reading; elsewhere the passes
// must agree (agreement()).
void DetectionRun::labelCandidates()
{
    std::vector<bool> used(m_candidates.size(), false);
    for (size_t i = 0; i < m_candidates.size(); ++i) {
        if (used[i])
            continue;
        std::vector<size_t> cluster{i};
        used[i] = true;
        for (size_t j = i + 1; j < m_candidates.size(); ++j)
            if (!used[j] && quadIou(m_candidates[i].quad, m_candidates[j].quad) >= 0.5) {
                cluster.push_back(j);
                used[j] = true;
            }
        const auto plainIt = std::find_if(cluster.begin(), cluster.end(),
                                          [&](size_t k) { return m_candidates[k].plain; });
        const Candidate &best = m_candidates[plainIt != cluster.end() ? *plainIt : cluster.front()];
        QString pass = best.pass;
        const LabelStatus status =
            plainIt != cluster.end() ? LabelStatus::Auto : agreement(cluster, best, &pass);
        if (status == LabelStatus::Rejected)
            continue;
        // One image's read waits for soft decoding, which may read the place on two images
        // (from another image's square, better fitted to the cells than this pass's).
        const bool pending = status == LabelStatus::Suggested;
        // A weak pass reading an ID outside the whitelist misread the place: no unread square
        // either, but it may still be a covered or cut marker of the set.
        if (!best.plain && !m_config.markers.allows(best.id)) {
            m_misread.push_back(best.quad);
            continue;
        }
        // Small reads: OpenCV reads spurious IDs off small blobs; below the smallest side a
        // read is kept only where its own code fits the cells clearly (and no other code does).
        // Such a blob may lie inside a marker the frame's searches still look for (camera-set
        // seed 9: a covered marker's light cells read as ID 1023), so it only keeps soft
        // decoding away from it, like a misread.
        if (shortestSide(best.quad) < m_config.minMarkerSide) {
            const aruco::CodeScore check = m_parts.scorer.score(m_gray, best.quad);
            const bool clear = shortestSide(best.quad) >= kSmallestReadable &&
                               check.id == best.id && check.fit >= kSmallFit &&
                               check.margin >= kSmallMargin && check.borderDark >= kSoftBorder;
            if (!clear) {
                m_misread.push_back(best.quad);
                if (best.plain && m_config.markers.allows(best.id)) // there, for a person to label
                    addHint(flag::SmallMarker, best.quad);
                continue;
            }
            pass += QStringLiteral("+checked_small"); // its own code fits clearly: see above
        }
        if (!pending)
            m_labelled.push_back(best.quad);     // a place some pass decoded is no unread square
        if (!m_config.markers.allows(best.id)) { // OpenCV's read of a foreign marker
            m_result.ignored.append({best.id, toCorners(best.quad)});
            continue;
        }
        if (pending)
            m_pendingSuggestions.push_back({best.id, best.quad, pass});
        else
            addLabel(best.id, best.quad, status, pass,
                     best.plain ? std::optional<bool>(best.blurred) : std::nullopt);
    }
}

// The suggestions soft decoding did not confirm, as suggestions.
void DetectionRun::addPendingSuggestions()
{
    for (const PendingSuggestion &s : m_pendingSuggestions) {
        if (s.confirmed)
            continue;
        addLabel(s.id, s.quad, LabelStatus::Suggested, s.pass);
        m_labelled.push_back(s.quad);
    }
    m_pendingSuggestions.clear();
}

// Constraining to the whitelist is what makes soft reads safe: a square of texture fits some
// code of the dictionary about as well as a blurred marker, but rarely one of a few whitelisted
// ones. With most of the dictionary allowed there is nothing to constrain to (on a real outdoor
// photo with all 1024 IDs allowed, textures soft-read as IDs 0 and 1023).
bool DetectionRun::constrainedToWhitelist() const
{
    return m_config.markers.whitelist().size() * 8 <= aruco::dictionarySize(m_parts.dictionaryId);
}

// Whether some pass read `quad`'s place, as a marker of the set or as a misread.
bool DetectionRun::decodedAt(const aruco::Quad &quad) const
{
    return overlapsAny(quad, m_labelled) || overlapsAny(quad, m_misread);
}

// Squares with a covered corner, which no detector pass returns: completed, fitted to the
// marker's edge on the full image and handed to soft decoding like OpenCV's rejected squares.
void DetectionRun::findClippedSquares()
{
    m_firstClipped = m_unread.size();
    for (const aruco::Quad &q :
         quadrefine::findClippedSquares(m_halfOutlines, m_half.size(), kSmallestReadable / 2.0)) {
        const aruco::Quad rough = scaled(q, 2.0);
        if (overlapsAny(rough, m_labelled) ||
            quadrefine::edgeContrast(m_gray, rough) < kClippedEdgeContrast)
            continue; // read already, or no dark square in a light margin: not worth fitting
        const aruco::Quad square = quadrefine::refine(m_gray, rough);
        if (overlapsAny(square, m_labelled))
            continue;
        // Where a pass misread the place, the cover may be what it read: the covered test
        // (flag only) looks again, soft decoding (labels) does not.
        if (!overlapsAny(square, m_misread))
            m_unread.push_back(square);
        m_clipped.push_back(square);
    }
}

// Dark regions of a restored image (`toFull`: its scale to the frame), as rectangles fitted to
// their edges there: a streaked marker, restored, shows its light margin again, but ringing and
// its own light cells leave its outline ragged, and OpenCV's polygon test drops it (seeds
// 701-703: 11 of the 12 unflagged frames with a small blurred marker had such an outline).
// Handed to soft decoding like OpenCV's rejected squares. (On the unrestored half image: seeds
// 1-6, 2 more frames with a missed marker flagged and 2 without: left out.)
void DetectionRun::findRestoredSquares(const cv::Mat &image,
                                       const std::vector<std::vector<cv::Point>> &outlines,
                                       double toFull)
{
    for (const aruco::Quad &rough :
         quadrefine::darkRectangles(outlines, image.size(), kSmallestReadable / 2.0)) {
        if (decodedAt(scaled(rough, toFull)) ||
            quadrefine::edgeContrast(image, rough) < kRestoredRoughContrast)
            continue;
        const aruco::Quad square = scaled(quadrefine::refine(image, rough), toFull);
        if (!decodedAt(square))
            m_unread.push_back(square);
    }
}

// Soft decoding of the squares no pass decoded, on every image the passes looked at; the same
// rule as above: the same whitelisted ID on two images labels, one image suggests. A weaker fit
// of a whitelisted code is evidence of a marker the blur made unreadable.
void DetectionRun::softDecodeUnread()
{
    const bool constrained = constrainedToWhitelist();
    struct Place {
        aruco::Quad quad;
        QSet<int> ids;
        QSet<int> viewsRead;
        QStringList passes;
        bool foreign = false; // a clear read of a code outside the whitelist
        bool hinted = false;
        // Evidence only, weaker still: it never takes a place from another square.
        bool blurredHinted = false;
        int tries = 1; // the squares scored here
    };
    // (Only where the whitelist is a small part of the dictionary: with all codes allowed, a
    // square of texture fits some allowed code about as well as the best.)
    const bool blurredAndConstrained = constrained && blurred();
    std::vector<double> fits;
    // Every image's reading of one square.
    const auto readPlace = [&](const aruco::Quad &q) {
        Place place{q, {}, {}, {}};
        for (size_t v = 0; v < m_views.size(); ++v) {
            const aruco::Quad inView = scaled(q, m_views[v].scale);
            if (shortestSide(inView) < kSmallestReadable / 2.0)
                continue;
            const aruco::CodeScore read = m_parts.scorer.score(
                *m_views[v].image, inView, blurredAndConstrained ? &fits : nullptr, kSoftBorder);
            const bool whitelisted = m_config.markers.allows(read.id);
            // Unconstrained, a read is a hint only where it would have been a clear soft read.
            place.hinted |= whitelisted && (constrained ? hint(read) : softRead(read));
            place.blurredHinted |=
                blurredAndConstrained && blurredHint(read, fits, m_config.markers);
            if (!softRead(read))
                continue;
            if (!whitelisted) {
                place.foreign = true;
                continue;
            }
            place.ids.insert(read.id);
            place.viewsRead.insert(int(v));
            place.passes << QLatin1String(m_views[v].soft);
            place.quad = scaled(read.corners, 1.0 / m_views[v].scale);
        }
        return place;
    };
    std::vector<Place> places;
    for (size_t u = 0; u < m_unread.size(); ++u) {
        const aruco::Quad &q = m_unread[u];
        if (!plausibleSquare(q, kSmallestReadable) || decodedAt(q))
            continue;
        // A place that read nothing is scored again with its next squares, up to
        // kSquaresPerPlace (the windows and images fit a blurred marker's outline differently);
        // past that only a completed square with a covered corner may take over (the rejected
        // squares are then the marker's inner parts).
        const auto same = std::find_if(places.begin(), places.end(),
                                       [&](const Place &p) { return quadIou(p.quad, q) >= 0.5; });
        if (same != places.end() && ((u < m_firstClipped && same->tries >= kSquaresPerPlace) ||
                                     !same->ids.isEmpty() || same->hinted || same->foreign))
            continue;
        if (same != places.end())
            ++same->tries;
        Place place = readPlace(q);
        if (same == places.end())
            places.push_back(place);
        else if (!place.ids.isEmpty() || place.hinted || place.foreign) {
            place.blurredHinted |= same->blurredHinted;
            place.tries = same->tries;
            *same = place;
        }
    }
    for (const Place &p : places) {
        const bool read = constrained && p.ids.size() == 1 && !p.foreign;
        const int id = read ? *p.ids.cbegin() : -1;
        QString passes = p.passes.join(u'+');
        bool confirmed = read && p.viewsRead.size() >= 2;
        for (const int view : {kRestoredHalfView, m_refocusedView}) {
            if (!read || confirmed || !p.viewsRead.contains(view))
                continue;
            if (const QString check = readsOnFrameRestored(p.quad, id, view); !check.isEmpty()) {
                confirmed = true;
                passes += u'+' + check;
            }
        }
        // A place a pass read on one image: labelled only where this confirms the same ID;
        // else its suggestion stands (and flags the frame).
        const auto suggested =
            std::find_if(m_pendingSuggestions.begin(), m_pendingSuggestions.end(),
                         [&](const PendingSuggestion &s) {
                             return !s.confirmed && overlapsAny(p.quad, {s.quad});
                         });
        if (suggested != m_pendingSuggestions.end()) {
            if (confirmed && suggested->id == id) {
                addLabel(id, p.quad, LabelStatus::Auto, passes);
                m_labelled.push_back(p.quad);
                suggested->confirmed = true;
            }
            continue;
        }
        if (read) {
            addLabel(id, p.quad, confirmed ? LabelStatus::Auto : LabelStatus::Suggested, passes);
            m_labelled.push_back(p.quad);
        } else if ((p.hinted || p.blurredHinted) && !decodedAt(p.quad)) {
            addHint(flag::RejectedCandidates, p.quad);
        }
    }
    addPendingSuggestions();
    m_result.rejectedCandidates = int(hintCount(flag::RejectedCandidates));
}

// A marker cut by the image border: OpenCV never sees it. A square of dark border, light margin
// and a whitelisted code in its visible cells flags the frame: a person may label the part or
// exclude the frame.
void DetectionRun::findCutMarker()
{
    if (m_quarter.empty())
        cv::resize(m_half, m_quarter, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    // At half size, and at quarter size for large markers (their black cells are wider than
    // the thresholding window at half size, which leaves them hollow).
    std::vector<aruco::Quad> cutSquares;
    for (const aruco::Quad &q :
         cutmarkers::findCutSquares(m_halfOutlines, m_half.size(), kSmallestReadable / 2.0))
        cutSquares.push_back(scaled(q, 2.0));
    for (const aruco::Quad &q : cutmarkers::findCutSquares(m_quarter, kSmallestReadable / 2.0))
        cutSquares.push_back(scaled(q, 4.0));
    for (const aruco::Quad &found : cutSquares) {
        if (overlapsAny(found, m_labelled))
            continue;
        if (quadrefine::edgeContrast(m_gray, found) < kCutRoughFullContrast)
            continue; // the fit is the costly part
        // The completed square is a guess past the border: fitted to its visible edges, then a
        // few sizes around it, and where a whole side is hidden, a few depths across the cut
        // (tuning seeds 1-12: 3 more frames with a cut marker flagged, none without one; the
        // same depths on the restored half below, 2 more and 6 without: left out).
        const aruco::Quad fitted = quadrefine::refine(m_gray, found);
        const cv::Point2f centre = (fitted[0] + fitted[1] + fitted[2] + fitted[3]) * 0.25f;
        for (const float grow : {1.0f, 0.92f, 1.08f}) {
            aruco::Quad square = fitted;
            for (cv::Point2f &p : square)
                p = centre + (p - centre) * grow;
            if (looksCut(m_gray, square, kCutRingSeparation, 0)) {
                addHint(flag::MarkerCut, square);
                return;
            }
        }
        // The depths only where the fitted square shows a marker's dark frame on an edge (its
        // border measured without comparing codes: seeds 1-12, the same frames flagged for a
        // third of the guesses). A depth is one more freedom to fit some code: deep ones leave
        // few cells inside, which several codes fit alike, so a guess must also read as one
        // code clearly before the others (held-out seeds 101-803 before that rule: 1 more frame
        // with a cut marker flagged, 4 more without, all at margin 0).
        const std::vector<aruco::Quad> deeper = cutmarkers::depthGuesses(fitted, m_gray.size());
        if (deeper.empty() || quadrefine::edgeContrast(m_gray, fitted) < kCutEdgeContrast ||
            m_parts.scorer.score(m_gray, fitted, nullptr, std::numeric_limits<double>::infinity())
                    .borderDark < kCutBorder)
            continue;
        for (const aruco::Quad &square : deeper)
            if (looksCut(m_gray, square, kCutRingSeparation, kHintMargin)) {
                addHint(flag::MarkerCut, square);
                return;
            }
    }
    // Where motion blur was undone, the restored half image as well, fitted and read there: a
    // streaked cut marker shows its outline and cells only once restored (camera-set seeds 1-6:
    // 6 more frames with a cut marker flagged, none without one).
    if (!m_restored.empty())
        hintFittedOnRestored(cutmarkers::findCutSquares(m_restoredOutlines, m_restored.size(),
                                                        kSmallestReadable / 2.0),
                             flag::MarkerCut, &DetectionRun::looksCut, 0, kCutRoughContrast);
}

// The first of `roughSquares` on the restored half image that, fitted there from an outline
// contrast of `minRoughContrast` up, `looks` like a marker (with the restored image's ring
// separation and `minMargin`) is hinted for `reason`.
void DetectionRun::hintFittedOnRestored(const std::vector<aruco::Quad> &roughSquares,
                                        const char *reason, Looks looks, double minMargin,
                                        double minRoughContrast)
{
    for (const aruco::Quad &rough : roughSquares) {
        if (overlapsAny(scaled(rough, 2.0), m_labelled) ||
            quadrefine::edgeContrast(m_restored, rough) < minRoughContrast)
            continue; // the fit is the costly part; restored textures give many rough squares
        const aruco::Quad fitted = quadrefine::refine(m_restored, rough);
        if ((this->*looks)(m_restored, fitted, kCutRestoredRingSeparation, minMargin)) {
            addHint(reason, scaled(fitted, 2.0));
            return;
        }
    }
}

// A marker with a corner covered by something in front (a cable, a gripper): OpenCV drops its
// five-sided outline, and soft decoding of the completed square reads the cover as cells. Its
// cells outside the covered corner, read as a cut marker's visible ones, flag the frame.
void DetectionRun::findCoveredMarker()
{
    // Only where nothing else flags the frame: the flag is what this adds, and a person looking
    // at a flagged frame sees the covered marker too.
    if (!reviewReasons().isEmpty())
        return;
    for (const aruco::Quad &square : m_clipped)
        if (!overlapsAny(square, m_labelled) &&
            looksCovered(m_gray, square, kCutRingSeparation, kHintMargin)) {
            addHint(flag::MarkerCovered, square);
            return;
        }
    // Where motion blur was undone, the restored half image's squares as well: a streaked
    // marker's outline and cells show only once restored (tuning seeds 1-12: every frame this
    // flags on the camera sets is found there).
    if (!m_restored.empty())
        hintFittedOnRestored(quadrefine::findClippedSquares(m_restoredOutlines, m_restored.size(),
                                                            kSmallestReadable / 2.0),
                             flag::MarkerCovered, &DetectionRun::looksCovered, kHintMargin,
                             kCutRoughContrast);
    if (!hintCount(flag::MarkerCovered) && constrainedToWhitelist())
        findCoveredOnClearlyDark();
}

// A grey cover is dark next to the light margin, so where it reaches past the margin the
// marker's outline runs on into the scene's and no square is left to complete. Only clearly dark
// pixels, the black frame and cells but not the cover, part them again (grey levels 20 and 45
// below the local mean instead of 30 flagged fewer). Seeds 1-12 and 101-103, 401-403, 501-503,
// 1201-1203: 11 more frames with a covered marker flagged (7 of them sharp), none without a
// miss; the same on the quarter image or rectangles on the usual outlines added none.
void DetectionRun::findCoveredOnClearlyDark()
{
    // Completed clipped squares and the least-area rectangles around the clearly dark regions of
    // `image`: with the cover cut away, a marker's dark region is often the square less a notch
    // too shallow for the clipped-square search, which the rectangle still follows.
    const auto roughSquares = [](const cv::Mat &image, const cv::Mat &mean) {
        const auto outlines = quadrefine::darkOutlines(image, mean, kClearlyDarkBy);
        std::vector<aruco::Quad> rough =
            quadrefine::findClippedSquares(outlines, image.size(), kSmallestReadable / 2.0);
        for (aruco::Quad &q :
             quadrefine::darkRectangles(outlines, image.size(), kSmallestReadable / 2.0))
            rough.push_back(std::move(q));
        return rough;
    };
    for (const aruco::Quad &q : roughSquares(m_half, m_halfMean)) {
        const aruco::Quad rough = scaled(q, 2.0);
        if (overlapsAny(rough, m_labelled) ||
            quadrefine::edgeContrast(m_gray, rough) < kClearlyDarkRoughContrast)
            continue;
        const aruco::Quad square = quadrefine::refine(m_gray, rough);
        if (!overlapsAny(square, m_labelled) &&
            looksCovered(m_gray, square, kCutRingSeparation, kHintMargin)) {
            addHint(flag::MarkerCovered, square);
            return;
        }
    }
    if (!m_restored.empty())
        hintFittedOnRestored(roughSquares(m_restored, m_restoredMean), flag::MarkerCovered,
                             &DetectionRun::looksCovered, kHintMargin,
                             kClearlyDarkRestoredRoughContrast);
}

// A square with a corner covered, on its marker's edge, whose cells outside one of its corners
// read as a cut marker's visible ones, and more strictly: the best code is a whitelisted one
// with a lead over the others (most cells are visible, so the codes separate; squares of texture
// and printed shapes with a corner hidden fit some code of the dictionary as well as a marker
// does).
bool DetectionRun::looksCovered(const cv::Mat &image, const aruco::Quad &square,
                                double ringSeparation, double minMargin) const
{
    if (quadrefine::edgeContrast(image, square) < kCutEdgeContrast)
        return false;
    std::vector<std::vector<cv::Point2f>> covers;
    for (int k = 0; k < 4; ++k)
        covers.push_back(cornerCover(square, k));
    // Below the border's darkness or the rings' separation the codes are not compared at all
    // (the ID stays -1): most squares end there.
    for (const aruco::CodeScore &read :
         m_parts.scorer.scoreEachHidden(image, square, covers, kCutBorder, ringSeparation))
        if (read.id >= 0 && m_config.markers.allows(read.id) && read.fit >= kCutFit &&
            read.margin >= minMargin && read.innerSpread >= kCutInnerSpread)
            return true;
    return false;
}

// Few cells of a cut square are visible, so several codes may fit alike: enough that a
// whitelisted code is among the best, on a square with a dark frame and a light margin; or,
// with a clearly dark frame, that some code fits the visible cells well (a cut marker of any ID
// is worth a look, to label or exclude); or, on a blurred frame, a strong outline around light
// and dark cells (below); or, on any frame, a clearly printed frame around light and dark cells
// whatever code they fit. Either way on the marker's edge (its outline's contrast), with every
// visible border cell darker than every visible margin cell: textures of real photos fit some
// code too, but rarely with two clean levels and a sharp outline.
bool DetectionRun::looksCut(const cv::Mat &image, const aruco::Quad &square, double ringSeparation,
                            double minMargin) const
{
    const double edgeContrast = quadrefine::edgeContrast(image, square);
    if (edgeContrast < kCutEdgeContrast)
        return false; // the cheap test first: most squares off a marker's edge end here
    std::vector<double> fits;
    // The codes are compared only past the rules' border and ring tests below; where the whole
    // code is inside, its rule has no ring test and the square is scored again without it (few
    // cut squares).
    aruco::CodeScore read = m_parts.scorer.score(image, square, &fits,
                                                 std::min(kSoftBorder, kCutBorder), ringSeparation);
    if (read.id < 0 && read.visibleBits == m_parts.scorer.bitsPerMarker())
        read = m_parts.scorer.score(image, square, &fits, kSoftBorder);
    // Only the black frame cut off (OpenCV keeps its squares off the border): the whole code is
    // inside and must read clearly as one of the set; with all codes allowed, squares on texture
    // at the border read as some code (an outdoor photo's paving did).
    if (read.visibleBits == m_parts.scorer.bitsPerMarker())
        return constrainedToWhitelist() && softRead(read) && m_config.markers.allows(read.id);
    if (blurred() && edgeContrast >= kBlurredCutEdgeContrast &&
        read.visibleBits >= kCutVisibleBits && read.borderDark >= kBlurredCutBorder &&
        read.ringSeparation >= 0 && read.innerSpread >= kBlurredCutInnerSpread)
        return true;
    if (read.visibleBits >= kCutVisibleBits && edgeContrast >= kClearFrameEdgeContrast &&
        read.borderDark >= kClearFrameBorder && read.ringSeparation >= kClearFrameRingSeparation &&
        read.innerSpread >= kCutInnerSpread)
        return true;
    if (read.visibleBits < kCutVisibleBits || read.fit < kCutFit ||
        read.ringSeparation < ringSeparation || read.innerSpread < kCutInnerSpread ||
        read.margin < minMargin)
        return false;
    const double whitelistedFit = bestAllowedFit(fits, m_config.markers);
    return (whitelistedFit >= read.fit - 0.02 && read.borderDark >= kCutBorder) ||
           read.borderDark >= kCutClearBorder;
}

// Evidence of a missed marker at a place: the reason to flag the frame, and where to look.
void DetectionRun::addHint(const char *reason, const aruco::Quad &quad)
{
    m_result.hints.append({QLatin1String(reason), toCorners(quad)});
}

qsizetype DetectionRun::hintCount(const char *reason) const
{
    return std::count_if(m_result.hints.cbegin(), m_result.hints.cend(),
                         [&](const ReviewHint &h) { return h.reason == QLatin1String(reason); });
}

// A frame is flagged where there is evidence of a marker present and not labelled, or of an
// uncertain label. Blur alone is no such evidence: a blurred frame whose markers were all read
// is a hard example, the most valuable training image, and carries `blurred` only. A frame too
// blurred to read anything proves nothing either way, so it is flagged.
QStringList DetectionRun::reviewReasons() const
{
    const QList<Label> &labels = m_result.labels;
    const bool suggestions = std::any_of(labels.cbegin(), labels.cend(), [](const Label &l) {
        return l.status == LabelStatus::Suggested;
    });
    const bool automatic = std::any_of(labels.cbegin(), labels.cend(), [](const Label &l) {
        return l.status == LabelStatus::Auto;
    });
    QStringList reasons;
    if (suggestions)
        reasons << QLatin1String(flag::UncertainMarker);
    if (m_result.rejectedCandidates > 0)
        reasons << QLatin1String(flag::RejectedCandidates);
    if (!automatic && m_frameBlurred)
        reasons << QLatin1String(flag::UnreadableBlur);
    if (m_atBorder)
        reasons << QLatin1String(flag::MarkerAtBorder);
    for (const char *placed : {flag::MarkerCut, flag::MarkerCovered, flag::SmallMarker})
        if (hintCount(placed) > 0)
            reasons << QLatin1String(placed);
    if (!automatic && !reasons.isEmpty())
        reasons.prepend(QLatin1String(flag::NoMarkerFound));
    return reasons;
}

void DetectionRun::setFlags()
{
    const QStringList reasons = reviewReasons();
    if (!reasons.isEmpty())
        m_result.flags << QLatin1String(flag::NeedsReview) << reasons;
    if (blurred())
        m_result.flags << QLatin1String(flag::Blurred);
    if (!m_result.ignored.isEmpty())
        m_result.flags << QLatin1String(flag::IgnoredMarker);
}

} // namespace markerlabel
