#pragma once

#include "domain/records.h"

#include <QStringList>

#include <functional>
#include <optional>

namespace markerlabel {

struct ImportResult;

struct BagImportOptions {
    QStringList topics; // empty: every image topic
    int every = 1;      // keep every N-th message of each topic
    // Seconds from the bag's start (metadata.yaml, else its first message).
    std::optional<double> startSeconds;
    std::optional<double> endSeconds;
    // Shard i of n (1-based): the i-th of n equal slices of the bag's time span.
    int shardIndex = 1;
    int shardCount = 1;
    QString framesDir;          // the project's frames folder
    QList<Source> knownSources; // the project's (ProjectStore::sources())
};

// Imports the image topics of one ROS bag: each message's frame is written beside the project
// (a CompressedImage byte for byte, a raw Image losslessly as PNG) under
// <framesDir>/<bag>-<identity>/<topic>-<hash>/<record time ns>[_<n>].<ext>, where the identity
// is the recording's content (RosBag::identity) and n counts the earlier messages of the topic
// at the same record time, so a re-run (of a copy, through a link) finds its frames and adds
// none twice, and repeated or non-monotonic times never share a file. Frames come out in time
// order per topic, each with its BagOrigin; the bag itself is added to the result's sources.
// A damaged bag keeps every frame before the damage and names it in a problem.
class BagImporter
{
public:
    using Progress = std::function<bool(int done, int total, const QString &what)>;
    explicit BagImporter(BagImportOptions options);
    void import(const QString &bagPath, ImportResult &result, const Progress &progress) const;

private:
    BagImportOptions m_options;
};

} // namespace markerlabel
