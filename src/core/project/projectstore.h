#pragma once

#include "detection/detectorconfig.h"
#include "domain/detection.h"
#include "domain/markerset.h"
#include "domain/records.h"
#include "domain/types.h"
#include "files/filelock.h"

#include <QDir>
#include <QHash>
#include <QJsonObject>
#include <QSet>
#include <QSqlDatabase>
#include <QString>

#include <functional>
#include <memory>
#include <optional>

class QSqlDatabase;

namespace markerlabel {

// The project: one SQLite file (WAL) through Qt Sql, image paths relative to it.
// Every mutating call is one transaction, so a process killed at any moment leaves every
// committed change. A lock file beside the project keeps a second process out.
// Threading: use an instance only from the thread that opened it.
class ProjectStore
{
public:
    static constexpr int kSchemaVersion = 9;
    static constexpr qint32 kApplicationId = 0x4D4C4250; // "MLBP"

    // ReadOnly: a second, read-only view of a project someone else (this process included) has
    // open; it takes no lock and changes nothing, so it can run on a worker thread.
    enum class OpenMode { OpenExisting, CreateIfMissing, ReadOnly };

    ProjectStore();
    ~ProjectStore();
    ProjectStore(const ProjectStore &) = delete;
    ProjectStore &operator=(const ProjectStore &) = delete;

    bool open(const QString &file, OpenMode mode, QString *error);
    void close();
    bool isOpen() const;
    QString filePath() const { return m_filePath; }
    QDir projectDir() const;
    // Where imported video frames are stored: "<project>.frames/" beside the project file.
    QString framesDir() const;
    QString absolutePath(const QString &storedPath) const;
    QString storedPath(const QString &absolutePath) const;
    QString lastError() const { return m_lastError; }
    // Set when open() migrated an older file; names the backup it made first.
    QString migrationBackup() const { return m_migrationBackup; }

    // Settings (key -> text).
    std::optional<QString> setting(const QString &key) const;
    bool setSetting(const QString &key, const QString &value);
    std::optional<MarkerSet> markerSet() const;
    MarkerSet markerSetOrDefault() const; // the RCLL set for a project that names none
    bool setMarkerSet(const MarkerSet &markers);
    // The detector settings the project was annotated with (the "detector" setting), as the
    // record it stores (with the OpenCV version) and parsed; nullopt before the first annotation.
    std::optional<QJsonObject> detectorRecord() const;
    std::optional<DetectorConfig> detectorConfig() const;
    bool setDetectorConfig(const DetectorConfig &config);

    // Frames. addFrames skips paths already in the project and returns how many it added.
    int addFrames(const QList<NewFrame> &frames, QString *error = nullptr);
    int frameCount() const;
    std::optional<Frame> frame(qint64 id) const;
    QList<Frame> frames() const; // in import order, with label counts
    // Frames auto-annotation should (re)run on: pending or failed ones, or with
    // `includeDone` also finished ones that no person has touched.
    QList<Frame> framesToAnnotate(bool includeDone) const;
    // Annotated frames a person has touched whose image identity is known: annotation checks
    // whether their image changed since (AnnotateJob's recheck).
    QList<Frame> framesTouchedByPeople() const;

    bool saveDetection(const FrameDetection &detection);
    bool saveDetections(const QList<FrameDetection> &detections);

    QList<FrameSignature> signatures() const;

    // What a person imported (paths absolute); recorded before the frames read from them.
    QList<Source> sources() const;
    bool addSources(const QList<Source> &sources);
    // Whether a frame at `absolutePath` lies inside a source or the project's frames folder:
    // only such frames are exported.
    bool isInsideSources(const QString &absolutePath, const QList<Source> &sources) const;
    bool
    setSplits(const QHash<qint64, QString> &splits); // frame id -> "train" | "val" | "test" | ""
    // A frame that arrives already labelled (an imported dataset), in one transaction.
    bool addImportedFrame(const NewFrame &frame, int width, int height, ReviewState state,
                          const QString &split, const QList<Label> &labels,
                          qint64 *frameId = nullptr, const FileIdentity &file = {});
    bool setSequences(const QList<SequenceAssignment> &assignments);

    bool setReviewState(qint64 frameId, ReviewState state);

    // Lazy access for review lists: ids first (cheap even for 100k frames), rows on demand.
    QList<qint64> frameIds(FrameFilter filter, FrameSort sort) const;
    QList<Frame>
    framesByIds(const QList<qint64> &ids) const; // same order as ids, missing ones skipped
    // Indexed by FrameFilter; then, at kFrameFilterCount + filter, how many of those frames a
    // person has decided on (reviewed, negative or excluded): "n of N reviewed" per view.
    QList<int> filterCounts() const;
    // The same from any thread, through a read-only connection of its own (WAL lets it read
    // while the owner writes); for views that must not wait on a large project.
    static QList<int> filterCountsOf(const QString &file);

    // Label edits, one transaction each. insertLabel keeps label.id when it is set (undo of a
    // delete puts the very same row back) and returns the id.
    std::optional<Label> label(qint64 id) const;
    qint64 insertLabel(const Label &label);
    bool updateLabel(const Label &label);
    bool deleteLabel(qint64 id);

    // Cached detections of an evaluated method; a set is one method with one fingerprint (model
    // file, predictions folder or detector configuration). A frame in a set without detections
    // was evaluated and had none.
    qint64 predictionSet(const QString &method, const QString &fingerprint);
    QSet<qint64> framesWithPredictions(qint64 setId) const;
    bool savePredictions(qint64 setId, const QHash<qint64, QList<Detection>> &detections);
    QHash<qint64, QList<Detection>> predictions(qint64 setId) const;

    // One transaction: delete `stale` labels, insert `fresh` ones, add flags (and needs_review).
    bool replaceSuggestions(const QList<qint64> &stale, const QList<Label> &fresh,
                            const QHash<qint64, QStringList> &addFlags);

    // One transaction for a batch of a model's proposals: each frame's stale model suggestions
    // deleted, the new ones inserted, its model flags replaced (needs_review kept while any
    // reason for review remains).
    bool saveProposals(const QList<FrameProposals> &batch);

    // Every frame in import order with its labels, ignored markers and hints, in one pass of
    // flat memory; `visit` returning false stops. False (lastError) if the store cannot be read.
    struct FrameRecord {
        Frame frame;
        QList<Label> labels;
        QList<IgnoredMarker> ignored;
        QList<ReviewHint> hints;
    };
    bool forEachFrame(const std::function<bool(const FrameRecord &)> &visit) const;

    QList<Label> labels(qint64 frameId) const;
    QHash<qint64, QList<Label>> labelsByFrame() const; // every label in one query
    QList<IgnoredMarker> ignoredMarkers(qint64 frameId) const;
    QList<ReviewHint> reviewHints(qint64 frameId) const;

    // Takes over every frame of the project `file` (one shard of a parallel run) with its
    // detection results, labels, review state and split, in one transaction; image paths are
    // rebased onto this project's folder. Frames already here are kept as they are. The marker
    // set and detector configuration must match this project's (they are taken over if it has
    // none). Sequences and suggestions are not rebuilt here: they span shards, so the caller
    // rebuilds them once all parts are in.
    bool mergeFrom(const QString &file, MergeSummary *summary, QString *error);
    ProjectCounts counts() const;
    bool integrityCheck(QString *error = nullptr) const;
    // SQLite's quick_check on the open file; open() runs it before writing unless told not to
    // (the window opens large projects at once and checks on a worker, see verifyFile()).
    bool quickCheck(QString *error) const;
    void setVerifyOnOpen(bool verify) { m_verifyOnOpen = verify; }
    // quick_check of `file` on a read-only connection of its own (any thread); empty when sound.
    static QString verifyFile(const QString &file);
    // Whether `file` is a MarkerLabel project by its content (SQLite header and application id),
    // whatever its name; an empty file named *.mlproj counts (a project not written yet).
    static bool isProjectFile(const QString &file);

    // Writes an empty project at an older schema `version`, as an older MarkerLabel would have;
    // for migration tests and tools.
    static bool createAtVersion(const QString &file, int version, QString *error);

private:
    bool openReadOnly(const QString &database, const QString &folder, QString *message);
    bool openForWriting(const QString &database, const QString &folder, QString *message);
    bool checkHeader(QSqlDatabase &db, int *schemaVersion, QString *message);
    bool createOrMigrate(int fromVersion, QString *error);
    bool readPart(const QString &partPath, MergeSummary *merged, QHash<qint64, QString> *rebased,
                  QList<Source> *sources);
    bool attachPart(QSqlDatabase &db, const QString &partPath);
    bool copyPart(QSqlDatabase &db, const QString &partPath, const QHash<qint64, QString> &rebased,
                  const QList<Source> &sources, MergeSummary *merged);
    bool inTransaction(const std::function<bool()> &work);
    bool writeDetections(const QList<FrameDetection> &detections);
    bool writeSources(const QList<Source> &sources);
    bool recordSourcesOfOldFrames(QString *error);
    bool fail(const QString &message) const;

    QString m_connectionName;
    QString m_filePath;
    std::unique_ptr<FileLock> m_lock;
    bool m_verifyOnOpen = true;
    QString m_migrationBackup;
    mutable QString m_lastError;
};

} // namespace markerlabel
