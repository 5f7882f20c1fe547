#pragma once

// The plain records the layers pass to each other: frames to import, what detection found, the
// review list's filters and sorts, counts. No behaviour and no dependency on the store.

#include "domain/keywords.h"
#include "domain/types.h"

#include <QByteArray>
#include <QList>
#include <QString>
#include <QStringList>

namespace markerlabel {

// What a person imported. Exports copy only frames that lie inside a source (or the project's
// frames folder), and merge refuses a part whose frames lie outside its own sources.
enum class SourceKind { Folder, Image, Video, Bag };
constexpr std::array<std::pair<SourceKind, const char *>, 4> keywordTable(SourceKind)
{
    return {{{SourceKind::Folder, "folder"},
             {SourceKind::Image, "image"},
             {SourceKind::Video, "video"},
             {SourceKind::Bag, "bag"}}};
}
struct Source {
    SourceKind kind = SourceKind::Folder;
    QString path;         // absolute and canonical
    QByteArray identity;  // a video's or bag's recordingIdentity; empty for folders and images
                          // (and for videos and bags of projects made before it was recorded)
    QString framesFolder; // absolute: where a video's or bag's frames are written
    bool operator==(const Source &) const = default;
};

// A frame to add to a project, as found by the importer.
struct NewFrame {
    QString absolutePath;
    QString displayName; // relative to the input root
    QString groupKey;    // frames that may form a sequence share it (a video, a numbered series)
    qint64 groupOrder = -1;
    std::optional<BagOrigin> bag = std::nullopt; // frames read from a ROS bag
};

// How a frame a person has touched (reviewed, labelled) stands when annotation runs again: its
// image as it was (nothing is written), the same bytes under a new time (the identity is
// refreshed), or another image (detected anew, back in the review queue).
enum class ImageRecheck { None, Unchanged, SameBytes, Changed };

// What auto-annotation found on one frame; written in one transaction.
struct FrameDetection {
    qint64 frameId = 0;
    bool ok = false;
    QString error;
    FileIdentity file; // the bytes the labels were read from
    ImageRecheck recheck = ImageRecheck::None;
    int width = 0;
    int height = 0;
    double sharpness = -1;
    QByteArray signature; // tiny grey thumbnail, to tell continuous frames from unrelated ones
    QList<Label> labels;
    QList<IgnoredMarker> ignored;
    QList<ReviewHint> hints;
    int rejectedCandidates = 0;
    QStringList flags;
};

// What a model's detections on one frame become: suggestions (never labels), the model flags
// of the frame, and the earlier model suggestions they replace.
struct FrameProposals {
    qint64 frameId = 0;
    QList<Label> suggestions; // verified first, then by confidence
    QStringList flags;        // model_sees_marker, model_disagrees
    QList<qint64> stale;      // earlier model suggestions of the frame, still waiting
    int verified = 0;
    int corrected = 0;
    int unverified = 0;
    QString error; // the frame could not be read for verification: nothing proposed
};

struct SequenceAssignment {
    qint64 frameId = 0;
    qint64 sequenceId = 0; // 0: none
    int index = -1;
};

struct FrameSignature {
    qint64 frameId = 0;
    QString groupKey;
    qint64 groupOrder = -1;
    QByteArray signature;
};

// Which frames a review list shows. Counts for each come from ProjectStore::filterCounts().
enum class FrameFilter {
    All,
    NeedsReview, // flagged and not yet reviewed
    Unreviewed,
    HasSuggestions,
    Accepted, // reviewed
    Manual,   // has a label drawn by a person
    Negatives,
    Excluded,
    HardExamples, // flagged for review at any time, or blurred, and not excluded; best sorted by
                  // sharpness
    ModelSuggestions, // a model's proposals wait for a person
};
inline constexpr int kFrameFilterCount = 10;
QString keyword(FrameFilter filter);

enum class FrameSort { ImportOrder, Name, Sequence, Sharpness };

// What ProjectStore::mergeFrom() took over from another project.
struct MergeSummary {
    int frames = 0;
    int labels = 0;
    int duplicates = 0;      // frames whose image was already in this project: left as they were
    QString shard;           // the part's "i/n" from annotate --shard, empty if it was no shard
    QStringList sourcePaths; // where the part's frames come from: said, so a person sees them
};

struct ProjectCounts {
    int frames = 0;
    int pending = 0;
    int done = 0;
    int failed = 0;
    int labels = 0;
    int ignoredMarkers = 0;
    int needsReview = 0;
    int sequences = 0;
};

} // namespace markerlabel
