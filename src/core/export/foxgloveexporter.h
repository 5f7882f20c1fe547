#pragma once

#include "project/projectstore.h"

#include <QJsonObject>
#include <QStringList>

#include <functional>

namespace markerlabel {

struct FoxgloveOptions {
    QString outDir;
    bool withImages = false; // also the frames themselves, so the file stands alone
};

struct FoxgloveSummary {
    QStringList files; // written, absolute
    int bags = 0;
    int messages = 0; // annotation messages (one per labelled frame)
    int labels = 0;
    int images = 0;       // image messages, with withImages
    QStringList problems; // frames left out ("file: reason"); the rest is written
    bool cancelled = false;
};

// Labels back into the recording, for Foxglove: one MCAP file per bag in `outDir`
// (`<bag>.markerlabel.mcap`) with one foxglove.ImageAnnotations message per labelled frame on
// `<image topic>/annotations`, logged at the frame's record time and stamped with its image's
// header stamp, so Foxglove's Image panel draws them over the camera when the recording and this
// file are opened together. Each label is its corner polygon (a closed line loop) coloured by its
// status, and its ID and name as text at its first corner. JSON message encoding with a JSON
// Schema of the message (Foxglove reads JSON natively, with no ROS message definitions on the
// machine, and the messages stay readable). With `withImages` the frames go in too, as
// foxglove.CompressedImage on the image topic (the CompressedImage bytes as recorded, raw frames
// as the lossless PNG stored). Frames of folders and videos have no recording to go back to and
// are not written. A file of that name is replaced only if MarkerLabel wrote it (its MCAP header
// says so). Runs on any thread with a store of its own (a read-only view).
class FoxgloveExporter
{
public:
    using Progress = std::function<bool(int done, int total)>; // false cancels

    static bool exportProject(const ProjectStore &store, const FoxgloveOptions &options,
                              FoxgloveSummary *summary, QString *error,
                              const Progress &progress = {});
    // What an export would write, read from a read-only view of `projectFile` (any thread).
    struct Preview {
        int bags = 0;
        int frames = 0; // frames of bags: one message each, empty where unlabelled
        int labels = 0;
        int notFromBags = 0; // labelled frames of folders and videos, which are not written
    };
    static Preview previewOf(const QString &projectFile);

    // The JSON Schemas written with the messages (foxglove.ImageAnnotations and
    // foxglove.CompressedImage), and one frame's annotations.
    static QByteArray imageAnnotationsSchema();
    static QByteArray compressedImageSchema();
    static QJsonObject annotationsOf(const Frame &frame, const QList<Label> &labels,
                                     const MarkerSet &markers);
    static QString fileNameFor(const QString &bagPath);
    static constexpr const char *kLibrary = "MarkerLabel";
};

} // namespace markerlabel
