#pragma once

#include "domain/records.h"

#include <QFileInfo>
#include <QHash>
#include <QStringList>

#include <atomic>
#include <functional>
#include <optional>

namespace markerlabel {

struct ImportOptions {
    int every = 1;     // keep every N-th video frame
    QString framesDir; // where extracted video frames go (ProjectStore::framesDir())
    QString skipDir;   // never descend here (the project's own frames folder)
    // Shard `shardIndex` of `shardCount` (1-based): of all inputs in import order (each image one
    // unit, each video one unit), only this contiguous slice is imported, so n processes can
    // share one large collection and their projects be merged afterwards.
    int shardIndex = 1;
    int shardCount = 1;
    // The project's sources so far (ProjectStore::sources()): a video or bag read before (the
    // same content under any name) writes its frames into the folder it had.
    QList<Source> knownSources;
    // ROS bags: the topics to read (empty: every image topic) and a time window in seconds from
    // the bag's start; `every` and the shard apply to bags too (a shard is a slice of time).
    QStringList bagTopics;
    QHash<QString, QStringList>
        bagTopicsByBag; // absolute bag path -> its topics (the window's choice)
    std::optional<double> bagStartSeconds;
    std::optional<double> bagEndSeconds;
};

struct Shard {
    int index = 1; // 1-based
    int count = 1;
};
// Parses "i/n" with 1 <= i <= n.
std::optional<Shard> parseShard(const QString &text, QString *error);

struct ImportProblem {
    QString file;
    QString message;
};

struct ImportResult {
    QList<NewFrame> frames;
    QList<Source> sources; // every input read (ProjectStore::addImport records them)
    QList<ImportProblem> problems;
    int skippedFiles = 0; // files in folders that are neither images nor videos
    QStringList notes; // what was left out on purpose (e.g. an export folder), said but no failure
    bool cancelled = false;
};

// Turns command-line or dropped inputs (folders, images, videos, ROS bags) into frames to add.
// Folders are walked recursively in natural order; videos are extracted to JPEG frames; a bag's
// image topics are written beside the project (BagImporter).
// Runs on any thread; `progress(done, total, what)` returning false cancels.
class Importer
{
public:
    using Progress = std::function<bool(int done, int total, const QString &what)>;
    explicit Importer(ImportOptions options);
    ImportResult collect(const QStringList &inputs, const Progress &progress = {}) const;

private:
    void addFolder(const QString &root, ImportResult &result) const;
    void addVideo(const QString &path, ImportResult &result, const Progress &progress) const;
    void addBag(const QString &path, ImportResult &result, const Progress &progress) const;
    QString framesFolderFor(const QString &video, const QByteArray &identity) const;
    ImportOptions m_options;
};

} // namespace markerlabel
