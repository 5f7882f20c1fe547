#pragma once

#include "domain/keywords.h"
#include "export/augmenter.h"
#include "export/datasetsplitter.h"
#include "export/exportmanifest.h"
#include "export/yoloformat.h"
#include "project/projectstore.h"

#include <QMap>

#include <array>
#include <atomic>
#include <functional>

namespace markerlabel {

enum class IncludeMode {
    Accepted, // accepted and manual labels; a frame with unreviewed automatic labels is left out
    Reviewed, // only frames a person reviewed (their automatic labels count as checked)
    All,      // accepted, manual and unreviewed automatic labels
};
enum class LinkMode { Copy, Hardlink, Symlink };

constexpr std::array<std::pair<IncludeMode, const char *>, 3> keywordTable(IncludeMode)
{
    return {{{IncludeMode::Accepted, "accepted"},
             {IncludeMode::Reviewed, "reviewed"},
             {IncludeMode::All, "all"}}};
}
constexpr std::array<std::pair<LinkMode, const char *>, 3> keywordTable(LinkMode)
{
    return {{{LinkMode::Copy, "copy"},
             {LinkMode::Hardlink, "hardlink"},
             {LinkMode::Symlink, "symlink"}}};
}

struct ExportOptions {
    QString outDir;
    YoloFormat format = YoloFormat::Detect;
    SplitOptions split;
    bool resplit = false; // ignore the splits frames got in earlier exports
    IncludeMode include = IncludeMode::Accepted;
    bool includeFlagged = false; // export frames still flagged needs_review
    double negatives = 0.1;      // at most this share of images are backgrounds
    int augment = 0;             // variants per labelled training image
    int blurSynthesis = 0;       // blurred variants per sharp labelled training image
    double sharpFrame = 100;     // sharpness at or above which a frame counts as sharp
    AugmentOptions augmentOptions;
    LinkMode link = LinkMode::Copy;
    bool force = false; // write into a non-empty folder that is not an earlier export
};

struct ExportItem {
    Frame frame;
    QString source; // absolute path of the image
    QList<Label> labels;
    Split split = Split::Train;
    QString name; // file name stem inside images/<split>/, unique there
};

struct ExportPlan {
    QString projectFile;
    QList<ExportItem> items;
    QMap<QString, int> leftOut; // reason -> frames
    QStringList leftOutFiles;   // "file: reason" where the reason is the file's own
    SplitResult split;
    MarkerSet markers;
    int labels = 0;
    QStringList protectedPaths; // every frame's image: an export never writes where these are
};

struct ExportSummary {
    int images = 0;
    int labels = 0;
    int backgrounds = 0;
    int augmented = 0;
    int blurred = 0;
    int filesWritten = 0;
    QStringList problems; // validation or write problems; empty on success
    // Frames left out while writing because their image is gone or no longer an image since it
    // was annotated ("file: reason"); the rest is written and validated without them.
    QStringList skipped;
    QStringList renamed; // "planned -> written" where a file that is not the export's had the name
    QStringList kept;    // the earlier export's files left in place because they changed since
    QStringList foreign; // validation problems of files the export did not write
    bool cancelled = false;
    QHash<qint64, QString> newSplits; // frames whose split the project should remember
};

// Writes an Ultralytics YOLO dataset from a project: images/{train,val,test}, labels/...,
// data.yaml, classes.txt and a manifest of every file written, so a re-export replaces exactly its
// own files and nothing else. plan() reads the store (on the store's thread) and writes nothing;
// write() needs only the plan, so it can run on a worker thread; the caller then stores
// summary.newSplits with ProjectStore::setSplits (exportProject() does all three).
class DatasetExporter
{
public:
    using Progress = std::function<bool(int done, int total)>; // false cancels

    static constexpr auto kManifest = ExportManifest::kFileName;

    DatasetExporter(const ProjectStore *store, ExportOptions options);
    ExportPlan plan() const;
    static bool write(const ExportOptions &options, const ExportPlan &plan, ExportSummary *summary,
                      QString *error, const Progress &progress = {});
    // plan, write, remember the splits.
    static bool exportProject(ProjectStore *store, const ExportOptions &options, ExportPlan *plan,
                              ExportSummary *summary, QString *error,
                              const Progress &progress = {});

    // Every file name a frame can have becomes a safe stem: no folders, no "..", no odd characters.
    static QString safeStem(const QString &displayName);
    static QString summaryText(const ExportPlan &plan, const ExportSummary *summary = nullptr);
    // Deterministic per frame and seed: the order frames are split in, the augmentation choices.
    static quint64 seededKey(quint64 seed, qint64 id);

private:
    QString leftOutBecause(const Frame &frame) const;
    QString takeLabels(const QList<Label> &labels, const MarkerSet &markers,
                       ExportItem *item) const;
    void limitBackgrounds(QList<ExportItem> *backgrounds, qsizetype labelled,
                          ExportPlan *plan) const;
    void splitAndName(QList<ExportItem> chosen, ExportPlan *plan) const;

    const ProjectStore *m_store;
    ExportOptions m_options;
};

} // namespace markerlabel
