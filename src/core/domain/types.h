#pragma once

#include <QList>
#include <QMetaType>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <QStringList>

#include <array>
#include <optional>

namespace markerlabel {

// Where a label came from.
enum class LabelSource { Aruco, Propagated, Manual, Model };
// Where a label stands in review. Suggestions count as labels only once accepted.
enum class LabelStatus { Auto, Suggested, Accepted, Rejected };
// How the project's detector judged a model's proposal inside its box: it read the same ID
// (exact corners), read another ID (the proposal carries the detector's), or read nothing (the
// model's own geometry). None for labels that are no model proposal.
enum class ModelCheck { None, Verified, Corrected, Unverified };
// A person's verdict on a whole frame.
enum class ReviewState { Unreviewed, Reviewed, Negative, Excluded };
// Whether auto-annotation has run on a frame.
enum class DetectState { Pending, Done, Failed };

QString keyword(LabelSource source);
QString keyword(LabelStatus status);
QString keyword(ModelCheck check); // empty for None
QString keyword(ReviewState state);
QString keyword(DetectState state);
std::optional<LabelSource> labelSourceFromString(const QString &text);
std::optional<LabelStatus> labelStatusFromString(const QString &text);
std::optional<ModelCheck> modelCheckFromString(const QString &text);
std::optional<ReviewState> reviewStateFromString(const QString &text);
std::optional<DetectState> detectStateFromString(const QString &text);

using Corners = std::array<QPointF, 4>; // OpenCV order: TL, TR, BR, BL of the printed marker

QRectF boundingBox(const Corners &corners);
// Whether a label with these corners normalises into [0, 1] on an image of this size: finite
// corners that span some area and overlap the image (what the store demands of every label).
bool fitsImage(const Corners &corners, int width, int height);
double iou(const QRectF &a, const QRectF &b); // intersection over union, 0 for empty boxes

struct Label {
    qint64 id = 0; // 0 until stored
    qint64 frameId = 0;
    int markerId = 0;
    int classIndex = -1;
    Corners corners{};
    QRectF box;
    LabelSource source = LabelSource::Aruco;
    LabelStatus status = LabelStatus::Auto;
    QString pass; // detector pass that found it, empty for manual labels
    // Model proposals: the model's name, its confidence and how the detector judged it.
    QString model;          // the model file's name
    QString modelSha256;    // and its content: which model it was, whatever its name
    double confidence = -1; // < 0: not a model's
    ModelCheck check = ModelCheck::None;
    QString createdAt;
    QString updatedAt;
};

// A detected marker outside the whitelist: never a label, kept so the report can say so.
struct IgnoredMarker {
    int markerId = 0;
    Corners corners{};
};

// Where a flag's evidence lies in the frame (a square cut by the border, an unread marker-like
// square, a marker too small to label), so the person knows where to look. `reason` is the flag.
struct ReviewHint {
    QString reason;
    Corners corners{};
    bool operator==(const ReviewHint &) const = default;
};

// Known reasons for a frame to be flagged; `needs_review` is set whenever any reason is.
namespace flag {
inline constexpr auto NeedsReview = "needs_review";
inline constexpr auto NoMarkerFound = "no_marker_found";
inline constexpr auto RejectedCandidates = "rejected_candidates";
inline constexpr auto LowSharpness =
    "low_sharpness"; // projects annotated before 0.6: blur was a review reason
inline constexpr auto MarkerAtBorder = "marker_at_border";
inline constexpr auto IgnoredMarker = "ignored_marker";
inline constexpr auto FewerThanNeighbours = "fewer_than_neighbours";
inline constexpr auto UncertainMarker =
    "uncertain_marker"; // a marker only one weak pass read: a suggestion
inline constexpr auto SmallMarker = "small_marker"; // read, but below the smallest side to label
inline constexpr auto MarkerVanished =
    "marker_vanished"; // labelled before and after in its sequence, not here
inline constexpr auto UnreadableBlur =
    "unreadable_blur";                          // nothing read in a frame blurred past reading
inline constexpr auto MarkerCut = "marker_cut"; // a marker-like square cut by the image border
inline constexpr auto MarkerCovered =
    "marker_covered"; // a marker-like square with a corner covered by something in front
// A model (markerlabel-cli assist) sees a marker where nothing is labelled, or sees another ID
// than the label at the same place (perhaps a wrong read).
inline constexpr auto ModelSeesMarker = "model_sees_marker";
inline constexpr auto ModelDisagrees = "model_disagrees";
// The image file changed after a person reviewed or labelled the frame: detected anew, back in
// the review queue (a person's labels kept, for the old image).
inline constexpr auto ImageChanged = "image_changed";
// Information, never a reason for review by itself: the frame is blurred (motion or defocus).
// A blurred frame whose markers were all read is a hard example with exact labels.
inline constexpr auto Blurred = "blurred";
// Every flag, as the report's schema lists them.
inline constexpr std::array kAll{NeedsReview,         NoMarkerFound,   RejectedCandidates,
                                 LowSharpness,        MarkerAtBorder,  IgnoredMarker,
                                 FewerThanNeighbours, UncertainMarker, SmallMarker,
                                 MarkerVanished,      UnreadableBlur,  MarkerCut,
                                 MarkerCovered,       ModelSeesMarker, ModelDisagrees,
                                 ImageChanged,        Blurred};
} // namespace flag

// Where a frame read from a ROS bag came from. `timestampNs` is the bag's record time (MCAP
// log_time, rosbag2 SQLite timestamp, ROS 1 record time), `stampNs` the image header's stamp.
struct BagOrigin {
    QString bagPath; // the bag, canonical: a rosbag2 folder, or one .mcap/.db3/.bag file
    QString topic;
    qint64 timestampNs = 0;
    qint64 stampNs = 0;
    QString frameId;
    bool operator==(const BagOrigin &) const = default;
};

// What an image file was when it was read: size and modification time, and a content hash of
// its bytes. A file is unchanged when size and time are the same, or else its hash is.
struct FileIdentity {
    qint64 size = -1; // -1: not known (frames annotated before MarkerLabel recorded it)
    qint64 mtimeNs = 0;
    QByteArray hash; // contentHash: 32 hex digits
    bool known() const { return size >= 0 && !hash.isEmpty(); }
    bool operator==(const FileIdentity &) const = default;
};

struct Frame {
    qint64 id = 0;
    QString path;        // relative to the project file's folder
    QString displayName; // relative to the input root it was imported from
    int width = 0;
    int height = 0;
    double sharpness = -1; // variance of the Laplacian at half size; < 0 while unknown
    qint64 sequenceId = 0; // 0: not part of a sequence
    int sequenceIndex = -1;
    ReviewState reviewState = ReviewState::Unreviewed;
    DetectState detectState = DetectState::Pending;
    QStringList flags;
    QString error;
    QString split;      // dataset split it was exported to or imported from, empty if none
    int labelCount = 0; // filled by queries that count labels
    std::optional<BagOrigin> bag; // set for frames imported from a ROS bag
    FileIdentity file;            // the image as it was annotated (or imported with labels)
};

} // namespace markerlabel

Q_DECLARE_METATYPE(markerlabel::Corners)
