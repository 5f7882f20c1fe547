#include "project/storesql.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// The schema: its history as migrations, and creating a file at an older version (for tests).

namespace markerlabel {

using namespace storesql;

namespace {
// A label normalises into [0, 1] only when its corners are numbers that span some area and its
// corners and box overlap the image of a frame of known size.
QString labelFitsItsFrame(const QString &event)
{
    QStringList checks{QStringLiteral("f.width > 0"), QStringLiteral("f.height > 0")};
    for (const char *v :
         {"x1", "y1", "x2", "y2", "x3", "y3", "x4", "y4", "box_x", "box_y", "box_w", "box_h"})
        checks << QStringLiteral("typeof(NEW.%1) IN ('real', 'integer') AND abs(NEW.%1) < 1e9")
                      .arg(QLatin1String(v));
    checks << QStringLiteral("max(NEW.x1, NEW.x2, NEW.x3, NEW.x4) > min(NEW.x1, NEW.x2, NEW.x3, "
                             "NEW.x4)")
           << QStringLiteral("max(NEW.y1, NEW.y2, NEW.y3, NEW.y4) > min(NEW.y1, NEW.y2, NEW.y3, "
                             "NEW.y4)")
           << QStringLiteral("max(NEW.x1, NEW.x2, NEW.x3, NEW.x4) >= 0")
           << QStringLiteral("min(NEW.x1, NEW.x2, NEW.x3, NEW.x4) <= f.width")
           << QStringLiteral("max(NEW.y1, NEW.y2, NEW.y3, NEW.y4) >= 0")
           << QStringLiteral("min(NEW.y1, NEW.y2, NEW.y3, NEW.y4) <= f.height")
           << QStringLiteral("NEW.box_x <= f.width AND NEW.box_y <= f.height")
           << QStringLiteral("NEW.box_x + NEW.box_w >= 0 AND NEW.box_y + NEW.box_h >= 0");
    return QStringLiteral("CREATE TRIGGER labels_fit_%1 BEFORE %2 ON labels WHEN NOT EXISTS ("
                          "SELECT 1 FROM frames f WHERE f.id = NEW.frame_id AND %3)"
                          " BEGIN SELECT RAISE(ABORT, 'a label must overlap the image of a frame "
                          "of known size (its frame has no size, or the label lies outside the "
                          "image or spans no area)'); END")
        .arg(event.toLower(), event, checks.join(QStringLiteral(" AND ")));
}

// Schema history; migration i brings a file from version i to i + 1. A new project runs them all.
const QStringList migrations[] = {
    // v1: frames, labels, settings.
    {
        QStringLiteral("CREATE TABLE settings (key TEXT PRIMARY KEY, value TEXT NOT NULL)"),
        QStringLiteral("CREATE TABLE frames ("
                       " id INTEGER PRIMARY KEY,"
                       " path TEXT NOT NULL UNIQUE,"
                       " display_name TEXT NOT NULL,"
                       " group_key TEXT NOT NULL DEFAULT '',"
                       " group_order INTEGER NOT NULL DEFAULT -1,"
                       " width INTEGER NOT NULL DEFAULT 0,"
                       " height INTEGER NOT NULL DEFAULT 0,"
                       " sharpness REAL NOT NULL DEFAULT -1,"
                       " signature BLOB,"
                       " sequence_id INTEGER NOT NULL DEFAULT 0,"
                       " sequence_index INTEGER NOT NULL DEFAULT -1,"
                       " review_state TEXT NOT NULL DEFAULT 'unreviewed'"
                       "   CHECK (review_state IN ('unreviewed','reviewed','negative','excluded')),"
                       " detect_state TEXT NOT NULL DEFAULT 'pending'"
                       "   CHECK (detect_state IN ('pending','done','failed')),"
                       " flags TEXT NOT NULL DEFAULT '',"
                       " error TEXT NOT NULL DEFAULT '',"
                       " rejected_candidates INTEGER NOT NULL DEFAULT 0,"
                       " created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
                       " updated_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')))"),
        QStringLiteral(
            "CREATE TABLE labels ("
            " id INTEGER PRIMARY KEY,"
            " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE,"
            " marker_id INTEGER NOT NULL,"
            " class_index INTEGER NOT NULL,"
            " x1 REAL NOT NULL, y1 REAL NOT NULL, x2 REAL NOT NULL, y2 REAL NOT NULL,"
            " x3 REAL NOT NULL, y3 REAL NOT NULL, x4 REAL NOT NULL, y4 REAL NOT NULL,"
            " box_x REAL NOT NULL, box_y REAL NOT NULL, box_w REAL NOT NULL, box_h REAL NOT NULL,"
            " source TEXT NOT NULL CHECK (source IN ('aruco','propagated','manual')),"
            " status TEXT NOT NULL CHECK (status IN ('auto','suggested','accepted','rejected')),"
            " pass TEXT NOT NULL DEFAULT '',"
            " created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
            " updated_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')))"),
        QStringLiteral("CREATE INDEX labels_frame ON labels(frame_id)"),
    },
    // v2: markers outside the whitelist are recorded, and frames are found by review state.
    {
        QStringLiteral("CREATE TABLE ignored_markers ("
                       " id INTEGER PRIMARY KEY,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE,"
                       " marker_id INTEGER NOT NULL,"
                       " x1 REAL NOT NULL, y1 REAL NOT NULL, x2 REAL NOT NULL, y2 REAL NOT NULL,"
                       " x3 REAL NOT NULL, y3 REAL NOT NULL, x4 REAL NOT NULL, y4 REAL NOT NULL)"),
        QStringLiteral("CREATE INDEX ignored_markers_frame ON ignored_markers(frame_id)"),
        QStringLiteral("CREATE INDEX frames_review ON frames(review_state, detect_state)"),
    },
    // v3: review filters find frames with suggestions or manual labels through an index.
    {
        QStringLiteral("CREATE INDEX labels_status ON labels(status, frame_id)"),
        QStringLiteral("CREATE INDEX labels_source ON labels(source, frame_id)"),
    },
    // v4: the dataset split a frame was exported to (or imported from), so re-exports keep it.
    {
        QStringLiteral("ALTER TABLE frames ADD COLUMN split TEXT NOT NULL DEFAULT ''"),
    },
    // v5: cached detections of evaluated methods (a model, a predictions folder, OpenCV), so a
    // threshold sweep never runs inference twice.
    {
        QStringLiteral("CREATE TABLE prediction_sets (id INTEGER PRIMARY KEY, method TEXT NOT NULL,"
                       " fingerprint TEXT NOT NULL, created_at TEXT NOT NULL DEFAULT "
                       "(strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
                       " UNIQUE(method, fingerprint))"),
        QStringLiteral("CREATE TABLE prediction_frames (set_id INTEGER NOT NULL REFERENCES "
                       "prediction_sets(id) ON DELETE CASCADE,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE, "
                       "PRIMARY KEY(set_id, frame_id))"),
        QStringLiteral("CREATE TABLE predictions (set_id INTEGER NOT NULL REFERENCES "
                       "prediction_sets(id) ON DELETE CASCADE,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE, "
                       "marker_id INTEGER NOT NULL,"
                       " x REAL NOT NULL, y REAL NOT NULL, w REAL NOT NULL, h REAL NOT NULL, "
                       "confidence REAL NOT NULL)"),
        QStringLiteral("CREATE INDEX predictions_set ON predictions(set_id, frame_id)"),
    },
    // v6: a model's proposals are labels of source 'model' with the model's name, confidence and
    // the detector's check (SQLite changes a CHECK only by rebuilding the table); cached
    // predictions keep a pose or OBB model's corners.
    {
        QStringLiteral(
            "CREATE TABLE labels_v6 ("
            " id INTEGER PRIMARY KEY,"
            " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE,"
            " marker_id INTEGER NOT NULL,"
            " class_index INTEGER NOT NULL,"
            " x1 REAL NOT NULL, y1 REAL NOT NULL, x2 REAL NOT NULL, y2 REAL NOT NULL,"
            " x3 REAL NOT NULL, y3 REAL NOT NULL, x4 REAL NOT NULL, y4 REAL NOT NULL,"
            " box_x REAL NOT NULL, box_y REAL NOT NULL, box_w REAL NOT NULL, box_h REAL NOT NULL,"
            " source TEXT NOT NULL CHECK (source IN ('aruco','propagated','manual','model')),"
            " status TEXT NOT NULL CHECK (status IN ('auto','suggested','accepted','rejected')),"
            " pass TEXT NOT NULL DEFAULT '',"
            " created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
            " updated_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
            " model TEXT NOT NULL DEFAULT '',"
            " confidence REAL NOT NULL DEFAULT -1,"
            " model_check TEXT NOT NULL DEFAULT ''"
            "   CHECK (model_check IN ('','verified','corrected','unverified')))"),
        QStringLiteral("INSERT INTO labels_v6(id, frame_id, marker_id, class_index, x1, y1, x2, y2,"
                       " x3, y3, x4, y4, box_x, box_y, box_w, box_h, source, status, pass,"
                       " created_at, updated_at) SELECT id, frame_id, marker_id, class_index, x1,"
                       " y1, x2, y2, x3, y3, x4, y4, box_x, box_y, box_w, box_h, source, status,"
                       " pass, created_at, updated_at FROM labels"),
        QStringLiteral("DROP TABLE labels"),
        QStringLiteral("ALTER TABLE labels_v6 RENAME TO labels"),
        QStringLiteral("CREATE INDEX labels_frame ON labels(frame_id)"),
        QStringLiteral("CREATE INDEX labels_status ON labels(status, frame_id)"),
        QStringLiteral("CREATE INDEX labels_source ON labels(source, frame_id)"),
        QStringLiteral("ALTER TABLE predictions ADD COLUMN corners TEXT NOT NULL DEFAULT ''"),
    },
    // v7: frames read from a ROS bag keep where they came from (bag, topic, record time, header
    // stamp and frame_id); '' / NULL for frames from folders and videos.
    {
        QStringLiteral("ALTER TABLE frames ADD COLUMN bag TEXT NOT NULL DEFAULT ''"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN bag_topic TEXT NOT NULL DEFAULT ''"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN bag_time_ns INTEGER"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN bag_stamp_ns INTEGER"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN bag_frame_id TEXT NOT NULL DEFAULT ''"),
    },
    // v8: where a flag's evidence lies (a cut square, an unread marker-like square, a marker too
    // small to label), drawn in the review window; written and replaced with the detection.
    {
        QStringLiteral("CREATE TABLE review_hints ("
                       " id INTEGER PRIMARY KEY,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE,"
                       " reason TEXT NOT NULL,"
                       " x1 REAL NOT NULL, y1 REAL NOT NULL, x2 REAL NOT NULL, y2 REAL NOT NULL,"
                       " x3 REAL NOT NULL, y3 REAL NOT NULL, x4 REAL NOT NULL, y4 REAL NOT NULL)"),
        QStringLiteral("CREATE INDEX review_hints_frame ON review_hints(frame_id)"),
    },
    // v9: each frame's image as it was annotated (size, modification time, content hash), so an
    // image changed since is left out of an export; a model proposal's model by content
    // (SHA-256) beside its name; and the sources a person imported (folders,
    // images, videos, bags with their content identity and frames folder), so an export copies
    // only frames inside them and a re-recording under an old name is told from the old one.
    {
        QStringLiteral("ALTER TABLE frames ADD COLUMN file_size INTEGER NOT NULL DEFAULT -1"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN file_mtime_ns INTEGER NOT NULL DEFAULT 0"),
        QStringLiteral("ALTER TABLE frames ADD COLUMN file_hash TEXT NOT NULL DEFAULT ''"),
        QStringLiteral("ALTER TABLE labels ADD COLUMN model_sha256 TEXT NOT NULL DEFAULT ''"),
        QStringLiteral("CREATE INDEX frames_file_hash ON frames(file_hash)"),
        QStringLiteral("CREATE TABLE sources ("
                       " id INTEGER PRIMARY KEY,"
                       " kind TEXT NOT NULL CHECK (kind IN ('folder','image','video','bag')),"
                       " path TEXT NOT NULL,"
                       " identity TEXT NOT NULL DEFAULT '',"
                       " frames_folder TEXT NOT NULL DEFAULT '',"
                       " created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
                       " UNIQUE(kind, path, identity))"),
        // A label normalises into [0, 1] only on a frame of some size that its box overlaps:
        // one that would not is refused here, by whichever path it comes (detection, an edit, a
        // merged part), instead of being found by the dataset's validation.
        labelFitsItsFrame(QStringLiteral("INSERT")),
        labelFitsItsFrame(QStringLiteral("UPDATE")),
    },
};
static_assert(std::size(migrations) == ProjectStore::kSchemaVersion);
} // namespace

bool ProjectStore::createOrMigrate(int fromVersion, QString *error)
{
    if (fromVersion == kSchemaVersion)
        return true;
    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    if (!db.transaction()) {
        *error = db.lastError().text();
        return false;
    }
    QSqlQuery q(db);
    for (int v = fromVersion; v < kSchemaVersion; ++v) {
        for (const QString &statement : migrations[v]) {
            if (!q.exec(statement)) {
                *error =
                    QStringLiteral("migration to v%1: %2").arg(v + 1).arg(q.lastError().text());
                db.rollback();
                return false;
            }
        }
    }
    if (fromVersion > 0 && fromVersion < 9 && !recordSourcesOfOldFrames(error)) {
        db.rollback();
        return false;
    }
    if (!q.exec(QStringLiteral("PRAGMA application_id=%1").arg(kApplicationId)) ||
        !q.exec(QStringLiteral("PRAGMA user_version=%1").arg(kSchemaVersion)) || !db.commit()) {
        *error = q.lastError().text();
        db.rollback();
        return false;
    }
    return true;
}

// A project from before sources were recorded: what its frames say of them. Bag frames lie in
// <frames folder>/<bag>-<hash>/<topic>-<hash>/, video frames in <frames folder>/<video>-<hash>/,
// and a still image's folder is where it was imported from.
bool ProjectStore::recordSourcesOfOldFrames(QString *error)
{
    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    QSqlQuery read(db);
    read.setForwardOnly(true);
    if (!read.exec(QStringLiteral("SELECT path, group_key, bag FROM frames"))) {
        *error = read.lastError().text();
        return false;
    }
    QList<Source> sources;
    QSet<QString> seen;
    while (read.next()) {
        const QString frame = absolutePath(read.value(0).toString());
        const QString groupKey = read.value(1).toString();
        const QString bag = read.value(2).toString();
        Source source;
        if (!bag.isEmpty()) {
            source = {SourceKind::Bag,
                      bag,
                      {},
                      QFileInfo(QFileInfo(frame).absolutePath()).absolutePath()};
        } else if (groupKey.startsWith(QLatin1String("video:"))) {
            source = {SourceKind::Video, groupKey.mid(6), {}, QFileInfo(frame).absolutePath()};
        } else {
            source = {SourceKind::Folder, QFileInfo(frame).absolutePath(), {}, {}};
        }
        const QString key = keywordOf(source.kind) + u'|' + source.path;
        if (!seen.contains(key)) {
            seen.insert(key);
            sources << source;
        }
    }
    if (!writeSources(sources)) {
        *error = m_lastError;
        return false;
    }
    return true;
}

bool ProjectStore::createAtVersion(const QString &file, int version, QString *error)
{
    if (version < 1 || version > kSchemaVersion || QFileInfo::exists(file)) {
        if (error)
            *error = QStringLiteral("cannot create %1 at schema version %2").arg(file).arg(version);
        return false;
    }
    const QString name =
        QStringLiteral("markerlabel-create-%1").arg(connectionCounter.fetchAndAddRelaxed(1));
    bool ok = true;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name);
        db.setDatabaseName(file);
        ok = db.open();
        QSqlQuery q(db);
        for (int v = 0; ok && v < version; ++v)
            for (const QString &statement : migrations[v])
                ok = ok && q.exec(statement);
        ok = ok && q.exec(QStringLiteral("PRAGMA application_id=%1").arg(kApplicationId)) &&
             q.exec(QStringLiteral("PRAGMA user_version=%1").arg(version));
        if (!ok && error)
            *error = q.lastError().text();
        db.close();
    }
    QSqlDatabase::removeDatabase(name);
    return ok;
}

} // namespace markerlabel
