#pragma once

// Every tuned value of the detector, grouped by the stage that uses it (docs/detection.md has the
// stages). Each field's unit, default and reason are in the field table of detectionparams.cpp,
// the one place they are written down: JSON, `detection_eval --params-table` and the docs'
// parameter table are all made from it.

#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <optional>

namespace markerlabel {

struct DetectionParams {
    // Whether the robust passes run at all (runDetection).
    struct Gate {
        double lowSharpness = 60.0;       // variance of the Laplacian at half size
        int smallestReadable = 10;        // px, a marker's shortest side
        double blurredFrame = 0.45;       // directional blur, 0..1
        double markerLikeBorder = 0.75;   // share of border cells
        double markerLikeInnerMin = 0.15; // share of inner cells
        double markerLikeInnerMax = 0.85; // share of inner cells
    } gate;
    // OpenCV's read of the frame and the half image (plainread.cpp).
    struct PlainRead {
        int minMarkerSide = 20;     // px
        double blurredEdge = 0.047; // edge width / marker side
        double smallFit = 0.85;     // correlation
        double smallMargin = 0.15;  // correlation
        double samePlaceIou = 0.5;  // box IoU
    } plain;
    // The restored images and the passes on them (restoration.cpp).
    struct Restoration {
        double noiseToSignal = 0.01;          // Wiener's ratio
        double shortestStreak = 2.5;          // px at half size
        double longestStreak = 30.0;          // px at half size
        double streakOvershoot = 1.0;         // px at half size
        double quarterOvershoot = 1.5;        // px at quarter size
        double defocusIsotropy = 0.15;        // cepstrum isotropy, 0..1
        double defocusRadiusPerLength = 0.45; // disc radius / cepstrum dip radius
    } restoration;
    // Soft decoding of the squares no pass read (softdecoding.cpp).
    struct SoftDecoding {
        double fit = 0.80;                 // correlation
        double margin = 0.10;              // correlation
        double border = 0.45;              // border darkness, 0..1
        double hintFit = 0.70;             // correlation
        double hintMargin = 0.03;          // correlation
        double blurredHintFit = 0.75;      // correlation
        double blurredHintLead = 0.02;     // correlation
        double blurredHintBorder = 0.55;   // border darkness, 0..1
        int squaresPerPlace = 3;           // squares
        double restoredRoughContrast = 30; // grey levels
        double clippedEdgeContrast = 10;   // grey levels
        int whitelistShare = 8;            // dictionary size / whitelist size
    } soft;
    // Markers cut by the image border (hiddenmarkers.cpp).
    struct CutMarkers {
        int visibleBits = 6;                    // inner cells
        double fit = 0.85;                      // correlation
        double border = 0.6;                    // border darkness, 0..1
        double clearBorder = 0.7;               // border darkness, 0..1
        double whitelistedLead = 0.02;          // correlation
        double edgeContrast = 40;               // grey levels
        double roughContrast = 30;              // grey levels
        double roughFullContrast = 20;          // grey levels
        double ringSeparation = 0.6;            // CodeScore::ringSeparation
        double restoredRingSeparation = 0.3;    // CodeScore::ringSeparation
        double innerSpread = 0.5;               // CodeScore::innerSpread
        double sizeStep = 0.08;                 // share of the fitted square's size
        double blurredEdgeContrast = 80;        // grey levels
        double blurredBorder = 0.5;             // border darkness, 0..1
        double blurredInnerSpread = 1.5;        // CodeScore::innerSpread
        double clearFrameBorder = 0.8;          // border darkness, 0..1
        double clearFrameRingSeparation = 0.85; // CodeScore::ringSeparation
        double clearFrameEdgeContrast = 80;     // grey levels
    } cut;
    // Markers with a corner covered (hiddenmarkers.cpp).
    struct CoveredMarkers {
        double coverAlongSides = 0.75;                // share of the side from the corner
        double coverToCentre = 0.6;                   // share of the way to the centre
        double coverPastCorner = 0.5;                 // share of the corner-centre distance
        double clearlyDarkBy = 30;                    // grey levels below the local mean
        double clearlyDarkRoughContrast = 30;         // grey levels
        double clearlyDarkRestoredRoughContrast = 45; // grey levels
    } covered;
    // What flags a frame (reviewflags.cpp).
    struct Flags {
        int borderMargin = 8; // px
    } flags;

    // Rule families switched off by name (ruleFamilies()), for ablation; empty in use.
    QStringList off;
    bool on(const char *family) const { return !off.contains(QLatin1String(family)); }

    // Every group as an object of its fields, and `off`.
    QJsonObject toJson() const;
    // Fields missing keep their defaults; an unknown group, field or family, a value of the
    // wrong type or one out of its range is an error naming it.
    static std::optional<DetectionParams> fromJson(const QJsonObject &json, QString *error);
    // A JSON file of them (detection_eval --params, annotate --detector-params); the error names
    // the file and, for a syntax error, the line.
    static std::optional<DetectionParams> fromFile(const QString &path, QString *error);
    // One line per field (group, name, default, unit, range, reason), for the docs' table.
    static QStringList fieldTable();

    bool operator==(const DetectionParams &other) const { return toJson() == other.toJson(); }
};

// The version of the detector's rules: raised whenever a rule changes what it decides, so the
// detector record of two rule sets differs even where their parameters do not.
inline constexpr int kRuleSetVersion = 2;

// A family of rules that `detection_eval --off NAME` (and DetectionParams::off) switches off.
struct RuleFamily {
    const char *name;
    const char *what;
};
const QList<RuleFamily> &ruleFamilies();

namespace rule {
inline constexpr auto HalfRead = "half_read";
inline constexpr auto Restoration = "restoration";
inline constexpr auto QuarterRestoration = "quarter_restoration";
inline constexpr auto Refocus = "refocus";
inline constexpr auto FrameRestoredCheck = "frame_restored_check";
inline constexpr auto SoftLabels = "soft_labels";
inline constexpr auto SoftHints = "soft_hints";
inline constexpr auto BlurredHints = "blurred_hints";
inline constexpr auto ClippedSquares = "clipped_squares";
inline constexpr auto RestoredSquares = "restored_squares";
inline constexpr auto CutMarkers = "cut_markers";
inline constexpr auto CutDepths = "cut_depths";
inline constexpr auto CutBlurred = "cut_blurred";
inline constexpr auto CutClearFrame = "cut_clear_frame";
inline constexpr auto CoveredMarkers = "covered_markers";
inline constexpr auto CoveredClearlyDark = "covered_clearly_dark";
inline constexpr auto SmallMarkerHints = "small_marker_hints";
inline constexpr auto UnreadableBlur = "unreadable_blur";
} // namespace rule

} // namespace markerlabel
