#include "project/projectstore.h"

#include "files/filelock.h"

#include <QAtomicInteger>
#include <QHash>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QStorageInfo>
#include <QUrl>
#include <QSqlQuery>
#include <QVariant>

#include <cerrno>
#include <cstring>

namespace markerlabel {

namespace {
QAtomicInteger<quint64> connectionCounter;

// Schema history; migration i brings a file from version i to i + 1. A new project runs them all.
const QStringList migrations[] = {
    // v1: frames, labels, settings.
    {
        QStringLiteral("CREATE TABLE settings (key TEXT PRIMARY KEY, value TEXT NOT NULL)"),
        QStringLiteral(
            "CREATE TABLE frames ("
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
        QStringLiteral(
            "CREATE TABLE ignored_markers ("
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
                       " fingerprint TEXT NOT NULL, created_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ','now')),"
                       " UNIQUE(method, fingerprint))"),
        QStringLiteral("CREATE TABLE prediction_frames (set_id INTEGER NOT NULL REFERENCES prediction_sets(id) ON DELETE CASCADE,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE, PRIMARY KEY(set_id, frame_id))"),
        QStringLiteral("CREATE TABLE predictions (set_id INTEGER NOT NULL REFERENCES prediction_sets(id) ON DELETE CASCADE,"
                       " frame_id INTEGER NOT NULL REFERENCES frames(id) ON DELETE CASCADE, marker_id INTEGER NOT NULL,"
                       " x REAL NOT NULL, y REAL NOT NULL, w REAL NOT NULL, h REAL NOT NULL, confidence REAL NOT NULL)"),
        QStringLiteral("CREATE INDEX predictions_set ON predictions(set_id, frame_id)"),
    },
};
static_assert(std::size(migrations) == ProjectStore::kSchemaVersion);


QString filterCondition(FrameFilter filter)
{
    const QString flagged = QStringLiteral("instr(',' || f.flags || ',', ',needs_review,') > 0");
    switch (filter) {
    case FrameFilter::All:
        return QStringLiteral("1");
    case FrameFilter::NeedsReview:
        return flagged + QStringLiteral(" AND f.review_state = 'unreviewed'");
    case FrameFilter::Unreviewed:
        return QStringLiteral("f.review_state = 'unreviewed'");
    case FrameFilter::HasSuggestions:
        return QStringLiteral("f.id IN (SELECT frame_id FROM labels WHERE status = 'suggested')");
    case FrameFilter::Accepted:
        return QStringLiteral("f.review_state = 'reviewed'");
    case FrameFilter::Manual:
        return QStringLiteral("f.id IN (SELECT frame_id FROM labels WHERE source = 'manual')");
    case FrameFilter::Negatives:
        return QStringLiteral("f.review_state = 'negative'");
    case FrameFilter::Excluded:
        return QStringLiteral("f.review_state = 'excluded'");
    case FrameFilter::HardExamples: // failures and blurred frames, labelled or not
        return QStringLiteral("(") + flagged + QStringLiteral(" OR instr(',' || f.flags || ',', ',blurred,') > 0)"
                                                             " AND f.review_state <> 'excluded'");
    }
    return QStringLiteral("1");
}

QString sortClause(FrameSort sort)
{
    switch (sort) {
    case FrameSort::ImportOrder:
        return QStringLiteral("f.id");
    case FrameSort::Name:
        return QStringLiteral("f.display_name, f.id");
    case FrameSort::Sequence:
        return QStringLiteral("f.sequence_id = 0, f.sequence_id, f.sequence_index, f.id");
    case FrameSort::Sharpness:
        return QStringLiteral("f.sharpness, f.id");
    }
    return QStringLiteral("f.id");
}

QString frameColumns()
{
    return QStringLiteral("f.id, f.path, f.display_name, f.width, f.height, f.sharpness, f.sequence_id,"
                          " f.sequence_index, f.review_state, f.detect_state, f.flags, f.error, f.split");
}

Frame frameFromQuery(const QSqlQuery &q)
{
    Frame f;
    f.id = q.value(0).toLongLong();
    f.path = q.value(1).toString();
    f.displayName = q.value(2).toString();
    f.width = q.value(3).toInt();
    f.height = q.value(4).toInt();
    f.sharpness = q.value(5).toDouble();
    f.sequenceId = q.value(6).toLongLong();
    f.sequenceIndex = q.value(7).toInt();
    f.reviewState = reviewStateFromString(q.value(8).toString()).value_or(ReviewState::Unreviewed);
    f.detectState = detectStateFromString(q.value(9).toString()).value_or(DetectState::Pending);
    f.flags = q.value(10).toString().split(u',', Qt::SkipEmptyParts);
    f.error = q.value(11).toString();
    f.split = q.value(12).toString();
    return f;
}

void bindCorners(QSqlQuery &q, const Corners &c)
{
    for (const QPointF &p : c) {
        q.addBindValue(p.x());
        q.addBindValue(p.y());
    }
}

Corners cornersFromQuery(const QSqlQuery &q, int first)
{
    Corners c;
    for (int i = 0; i < 4; ++i)
        c[i] = QPointF(q.value(first + 2 * i).toDouble(), q.value(first + 2 * i + 1).toDouble());
    return c;
}

// Qt binds a null QString as SQL NULL; the schema wants '' for "none".
QString notNull(const QString &text) { return text.isNull() ? QStringLiteral("") : text; }

// The one INSERT for label rows written by detection, import and suggestions.
const QString insertLabelSql = QStringLiteral(
    "INSERT INTO labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
    " box_x, box_y, box_w, box_h, source, status, pass) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");

void bindLabel(QSqlQuery &q, qint64 frameId, const Label &l)
{
    q.addBindValue(frameId);
    q.addBindValue(l.markerId);
    q.addBindValue(l.classIndex);
    bindCorners(q, l.corners);
    const QRectF box = boundingBox(l.corners);
    q.addBindValue(box.x());
    q.addBindValue(box.y());
    q.addBindValue(box.width());
    q.addBindValue(box.height());
    q.addBindValue(keyword(l.source));
    q.addBindValue(keyword(l.status));
    q.addBindValue(notNull(l.pass));
}

bool looksLikeSqlite(const QString &path, QString *error)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        *error = QStringLiteral("cannot read project %1: %2").arg(path, file.errorString());
        return false;
    }
    const QByteArray head = file.read(16);
    if (head.isEmpty())
        return true; // an empty file is a project not yet written
    if (head != QByteArray("SQLite format 3\0", 16)) {
        *error = QStringLiteral("%1 is not a MarkerLabel project (not an SQLite file); left unchanged")
                     .arg(path);
        return false;
    }
    return true;
}
} // namespace

ProjectStore::ProjectStore()
    : m_connectionName(QStringLiteral("markerlabel-%1").arg(connectionCounter.fetchAndAddRelaxed(1)))
{
}

ProjectStore::~ProjectStore() { close(); }

bool ProjectStore::isOpen() const
{
    return QSqlDatabase::contains(m_connectionName) && QSqlDatabase::database(m_connectionName, false).isOpen();
}

void ProjectStore::close()
{
    if (QSqlDatabase::contains(m_connectionName)) {
        {
            QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
            if (db.isOpen()) {
                if (m_lock) // only the writer checkpoints
                    QSqlQuery(db).exec(QStringLiteral("PRAGMA wal_checkpoint(TRUNCATE)"));
                db.close();
            }
        }
        QSqlDatabase::removeDatabase(m_connectionName);
    }
    m_lock.reset(); // after SQLite let go of the file: closing a descriptor drops its POSIX locks
}

bool ProjectStore::fail(const QString &message) const
{
    m_lastError = message;
    return false;
}

namespace {
// SQLite's primary result codes that say what went wrong, so a message can say it too.
constexpr int kSqliteReadOnly = 8;
constexpr int kSqliteIoError = 10;
constexpr int kSqliteCorrupt = 11;
constexpr int kSqliteFull = 13;
constexpr int kSqliteCantOpen = 14;
constexpr int kSqliteNotADatabase = 26;

int primaryCode(const QSqlError &e) { return e.nativeErrorCode().toInt() & 0xff; }

// SQLite says "unable to open" or "disk I/O error" when it cannot make its -shm or -wal file on a
// full disk: ask the file system.
bool diskFull(const QString &dir)
{
    const QStorageInfo storage(dir);
    return storage.isValid() && storage.bytesAvailable() < 256 * 1024;
}

// Why an open or a first statement failed, in the user's terms.
QString openFailure(const QString &path, const QSqlError &e)
{
    const QString dir = QFileInfo(path).absolutePath();
    if (diskFull(dir) && primaryCode(e) != kSqliteCorrupt && primaryCode(e) != kSqliteNotADatabase)
        return QStringLiteral("cannot open project %1: the disk is full (%2); the project itself was not changed")
            .arg(path, e.text());
    switch (primaryCode(e)) {
    case kSqliteFull:
        return QStringLiteral("cannot open project %1: the disk is full (%2); the project itself was not changed")
            .arg(path, e.text());
    case kSqliteReadOnly:
    case kSqliteCantOpen:
        return QStringLiteral("cannot open project %1 for writing: %2 or the file is read-only or not accessible (%3)")
            .arg(path, dir, e.text());
    case kSqliteIoError:
        return QStringLiteral("cannot open project %1: input/output error (%2); the disk may be full or failing")
            .arg(path, e.text());
    case kSqliteCorrupt:
    case kSqliteNotADatabase:
        return QStringLiteral("project %1 is damaged or not an SQLite file (%2); it was not changed").arg(path, e.text());
    default:
        return QStringLiteral("cannot open project %1: %2").arg(path, e.text());
    }
}

QString lockFailure(const QString &path, const FileLock &lock, FileLock::Result result)
{
    const QString dir = QFileInfo(path).absolutePath();
    if (result != FileLock::Result::Busy && diskFull(dir))
        return QStringLiteral("cannot create project %1: the disk is full").arg(path);
    if (result == FileLock::Result::Busy)
        return QStringLiteral("project %1 is open in another process (a MarkerLabel writing to it, perhaps under "
                              "another name or link); close it first")
            .arg(path);
    switch (lock.errorCode()) {
    case EACCES:
    case EPERM:
    case EROFS:
        return QFileInfo::exists(path)
                   ? QStringLiteral("project %1 is read-only (no write permission on the file or its folder %2): it can "
                                    "be read (summary, report) but not changed")
                         .arg(path, dir)
                   : QStringLiteral("cannot create project %1: no write permission in %2").arg(path, dir);
    case ENOSPC:
    case EDQUOT:
        return QStringLiteral("cannot create project %1: the disk is full").arg(path);
    default:
        return QStringLiteral("cannot open project %1: %2").arg(path, QString::fromLocal8Bit(std::strerror(lock.errorCode())));
    }
}
} // namespace

bool ProjectStore::open(const QString &file, OpenMode mode, QString *error)
{
    close();
    bool removeOnFailure = false;
    QString databasePath;
    auto failed = [&](const QString &message) {
        close();
        if (removeOnFailure) // nothing of the user's was in it: a half-made project is no project
            for (const char *suffix : {"", "-wal", "-shm", "-journal"})
                QFile::remove(databasePath + QLatin1String(suffix));
        m_lastError = message;
        if (error)
            *error = message;
        return false;
    };
    const QFileInfo info(file);
    // Paths of frames are stored relative to the project as the user spells it; SQLite gets the
    // file with its links resolved, so a link and its target share one -wal and -shm.
    m_filePath = info.absoluteFilePath();
    const QString database = info.exists() ? info.canonicalFilePath() : m_filePath;
    databasePath = database;
    const bool exists = info.exists();
    if (!exists && mode != OpenMode::CreateIfMissing)
        return failed(QStringLiteral("project %1 does not exist").arg(m_filePath));
    if (exists && !info.isFile())
        return failed(QStringLiteral("project %1 is not a file").arg(m_filePath));
    const QFileInfo dirInfo(QFileInfo(m_filePath).absolutePath());
    if (!dirInfo.exists() || !dirInfo.isDir())
        return failed(QStringLiteral("cannot create project %1: folder %2 does not exist")
                          .arg(m_filePath, dirInfo.absoluteFilePath()));
    QString message;
    if (exists && !looksLikeSqlite(m_filePath, &message))
        return failed(message);

    if (mode == OpenMode::ReadOnly) {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
        // In a folder nobody can write in, no writer can exist, and SQLite could not make the
        // -shm file a WAL reader needs: read the file as immutable.
        const bool folderWritable = QFileInfo(dirInfo.absoluteFilePath()).isWritable();
        if (folderWritable) {
            db.setDatabaseName(database);
            db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=5000"));
        } else {
            db.setDatabaseName(QStringLiteral("file:%1?immutable=1").arg(QString::fromUtf8(QUrl::toPercentEncoding(database, "/"))));
            db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_OPEN_URI;QSQLITE_BUSY_TIMEOUT=5000"));
        }
        if (!db.open())
            return failed(QStringLiteral("cannot read project %1: %2").arg(m_filePath, db.lastError().text()));
        QSqlQuery q(db);
        if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
            return failed(openFailure(m_filePath, q.lastError()));
        if (q.value(0).toInt() != kSchemaVersion)
            return failed(QStringLiteral("project %1 is not at schema version %2; open it for writing once first")
                              .arg(m_filePath)
                              .arg(kSchemaVersion));
        return true;
    }
    // One writer per file, whatever name or link it is reached by.
    m_lock = std::make_unique<FileLock>();
    const FileLock::Result locked = m_lock->lockExclusive(database, mode == OpenMode::CreateIfMissing);
    if (locked != FileLock::Result::Locked)
        return failed(lockFailure(m_filePath, *m_lock, locked));
    removeOnFailure = m_lock->created();

    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
    db.setDatabaseName(database);
    db.setConnectOptions(QStringLiteral("QSQLITE_BUSY_TIMEOUT=5000;QSQLITE_OPEN_URI")); // URIs for ATTACH (merge)
    if (!db.open())
        return failed(openFailure(m_filePath, db.lastError()));

    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
        return failed(openFailure(m_filePath, q.lastError()));
    const int version = q.value(0).toInt();
    q.exec(QStringLiteral("PRAGMA application_id"));
    const qint32 appId = q.next() ? q.value(0).toInt() : 0;
    q.finish();
    if (version > kSchemaVersion)
        return failed(QStringLiteral("project %1 has schema version %2, newer than this MarkerLabel reads (%3);"
                                     " update MarkerLabel. The file was not changed.")
                          .arg(m_filePath)
                          .arg(version)
                          .arg(kSchemaVersion));
    if (version > 0 && appId != kApplicationId)
        return failed(QStringLiteral("%1 is an SQLite file but not a MarkerLabel project; left unchanged").arg(m_filePath));
    if (version == 0) {
        q.exec(QStringLiteral("SELECT count(*) FROM sqlite_master"));
        if (q.next() && q.value(0).toInt() > 0)
            return failed(QStringLiteral("%1 is an SQLite file but not a MarkerLabel project; left unchanged").arg(m_filePath));
        q.finish();
    }
    // A damaged page would be read as if sound (rows missing, labels lost on export) and written
    // over: check before anything is written.
    if (version > 0 && m_verifyOnOpen && !quickCheck(&message))
        return failed(QStringLiteral("project %1 is damaged (SQLite reports: %2); it was not changed. Restore a "
                                     "backup, or recover what is readable with: sqlite3 %1 .recover")
                          .arg(m_filePath, message));

    if (version > 0 && version < kSchemaVersion) {
        // Keep the old file as it was, in case the user needs an older MarkerLabel again.
        m_migrationBackup = QStringLiteral("%1.v%2.bak").arg(m_filePath).arg(version);
        QSqlQuery backup(db);
        QFile::remove(m_migrationBackup);
        if (!backup.exec(QStringLiteral("VACUUM INTO '%1'").arg(QString(m_migrationBackup).replace(u'\'', QStringLiteral("''")))))
            return failed(QStringLiteral("cannot back up %1 before migrating it: %2")
                              .arg(m_filePath, backup.lastError().text()));
    }

    for (const char *pragma : {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=NORMAL", "PRAGMA foreign_keys=ON"}) {
        if (!q.exec(QString::fromLatin1(pragma)))
            return failed(openFailure(m_filePath, q.lastError()));
        q.finish();
    }
    if (!createOrMigrate(version, &message))
        return failed(primaryCode(db.lastError()) == kSqliteFull || message.contains(QLatin1String("full"))
                              || diskFull(dirInfo.absoluteFilePath())
                          ? QStringLiteral("cannot set up project %1: the disk is full (%2)").arg(m_filePath, message)
                          : QStringLiteral("cannot set up project %1: %2").arg(m_filePath, message));
    return true;
}

bool ProjectStore::isProjectFile(const QString &file)
{
    const QFileInfo info(file);
    if (!info.isFile())
        return false;
    if (info.size() == 0)
        return info.suffix().compare(QLatin1String("mlproj"), Qt::CaseInsensitive) == 0;
    QFile f(file);
    if (!f.open(QIODevice::ReadOnly))
        return false;
    const QByteArray head = f.read(100);
    if (head.size() < 72 || !head.startsWith(QByteArray("SQLite format 3\0", 16)))
        return false;
    const quint32 id = (quint32(uchar(head[68])) << 24) | (quint32(uchar(head[69])) << 16) | (quint32(uchar(head[70])) << 8)
                       | quint32(uchar(head[71]));
    return id == quint32(kApplicationId);
}

QString ProjectStore::verifyFile(const QString &file)
{
    ProjectStore reader;
    QString error;
    if (!reader.open(file, OpenMode::ReadOnly, &error))
        return error;
    if (!reader.quickCheck(&error))
        return QStringLiteral("project %1 is damaged (SQLite reports: %2). It was closed; restore a backup, or recover "
                              "what is readable with: sqlite3 %1 .recover")
            .arg(file, error);
    return {};
}

bool ProjectStore::quickCheck(QString *error) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    if (!q.exec(QStringLiteral("PRAGMA quick_check(5)"))) {
        *error = q.lastError().text();
        return false;
    }
    QStringList problems;
    while (q.next())
        problems << q.value(0).toString();
    if (problems == QStringList{QStringLiteral("ok")})
        return true;
    *error = problems.isEmpty() ? QStringLiteral("no answer from quick_check") : problems.join(QStringLiteral("; "));
    return false;
}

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
                *error = QStringLiteral("migration to v%1: %2").arg(v + 1).arg(q.lastError().text());
                db.rollback();
                return false;
            }
        }
    }
    if (!q.exec(QStringLiteral("PRAGMA application_id=%1").arg(kApplicationId))
        || !q.exec(QStringLiteral("PRAGMA user_version=%1").arg(kSchemaVersion)) || !db.commit()) {
        *error = q.lastError().text();
        db.rollback();
        return false;
    }
    return true;
}

bool ProjectStore::inTransaction(const std::function<bool()> &work)
{
    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    if (!db.isOpen())
        return fail(QStringLiteral("no project is open"));
    if (!db.transaction())
        return fail(db.lastError().text());
    if (!work()) {
        db.rollback();
        return false;
    }
    if (!db.commit()) {
        const QString message = db.lastError().text();
        db.rollback();
        return fail(message);
    }
    return true;
}

QDir ProjectStore::projectDir() const { return QFileInfo(m_filePath).absoluteDir(); }

QString ProjectStore::framesDir() const { return m_filePath + QStringLiteral(".frames"); }

QString ProjectStore::absolutePath(const QString &storedPath) const
{
    return QDir::cleanPath(projectDir().absoluteFilePath(storedPath));
}

QString ProjectStore::storedPath(const QString &absolutePath) const
{
    return projectDir().relativeFilePath(absolutePath);
}

std::optional<QString> ProjectStore::setting(const QString &key) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT value FROM settings WHERE key = ?"));
    q.addBindValue(key);
    if (q.exec() && q.next())
        return q.value(0).toString();
    return std::nullopt;
}

bool ProjectStore::setSetting(const QString &key, const QString &value)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("INSERT INTO settings(key, value) VALUES(?, ?)"
                                 " ON CONFLICT(key) DO UPDATE SET value = excluded.value"));
        q.addBindValue(key);
        q.addBindValue(value);
        return q.exec() || fail(q.lastError().text());
    });
}

std::optional<MarkerSet> ProjectStore::markerSet() const
{
    const std::optional<QString> text = setting(QStringLiteral("marker_set"));
    if (!text)
        return std::nullopt;
    return MarkerSet::fromJson(QJsonDocument::fromJson(text->toUtf8()).object());
}

MarkerSet ProjectStore::markerSetOrDefault() const
{
    return markerSet().value_or(*MarkerSet::preset(QStringLiteral("rcll")));
}

std::optional<QJsonObject> ProjectStore::detectorRecord() const
{
    const std::optional<QString> text = setting(QStringLiteral("detector"));
    if (!text)
        return std::nullopt;
    return QJsonDocument::fromJson(text->toUtf8()).object();
}

std::optional<DetectorConfig> ProjectStore::detectorConfig() const
{
    const std::optional<QJsonObject> record = detectorRecord();
    return record ? DetectorConfig::fromJson(*record) : std::nullopt;
}

bool ProjectStore::setDetectorConfig(const DetectorConfig &config)
{
    return setSetting(QStringLiteral("detector"), QString::fromUtf8(QJsonDocument(config.toJson()).toJson(QJsonDocument::Compact)));
}

bool ProjectStore::setMarkerSet(const MarkerSet &markers)
{
    return setSetting(QStringLiteral("marker_set"),
                      QString::fromUtf8(QJsonDocument(markers.toJson()).toJson(QJsonDocument::Compact)));
}

int ProjectStore::addFrames(const QList<NewFrame> &frames, QString *error)
{
    int added = 0;
    const bool ok = inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("INSERT OR IGNORE INTO frames(path, display_name, group_key, group_order)"
                                 " VALUES(?, ?, ?, ?)"));
        for (const NewFrame &f : frames) {
            q.addBindValue(storedPath(f.absolutePath));
            q.addBindValue(notNull(f.displayName));
            q.addBindValue(notNull(f.groupKey));
            q.addBindValue(f.groupOrder);
            if (!q.exec())
                return fail(q.lastError().text());
            added += q.numRowsAffected();
        }
        return true;
    });
    if (!ok) {
        added = 0;
        if (error)
            *error = m_lastError;
    }
    return added;
}

int ProjectStore::frameCount() const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    return q.exec(QStringLiteral("SELECT count(*) FROM frames")) && q.next() ? q.value(0).toInt() : 0;
}

std::optional<Frame> ProjectStore::frame(qint64 id) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT %1, (SELECT count(*) FROM labels l WHERE l.frame_id = f.id)"
                             " FROM frames f WHERE f.id = ?").arg(frameColumns()));
    q.addBindValue(id);
    if (!q.exec() || !q.next())
        return std::nullopt;
    Frame f = frameFromQuery(q);
    f.labelCount = q.value(13).toInt();
    return f;
}

QList<Frame> ProjectStore::frames() const
{
    QList<Frame> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT %1, coalesce(c.n, 0) FROM frames f"
                          " LEFT JOIN (SELECT frame_id, count(*) AS n FROM labels GROUP BY frame_id) c"
                          " ON c.frame_id = f.id ORDER BY f.id").arg(frameColumns()));
    while (q.next()) {
        result.append(frameFromQuery(q));
        result.last().labelCount = q.value(13).toInt();
    }
    return result;
}

QList<Frame> ProjectStore::framesToAnnotate(bool includeDone) const
{
    // A frame a person has touched (reviewed, or any label not straight from the detector) is
    // never re-annotated: auto-annotation must not undo human work.
    const QString untouched = QStringLiteral(
        "(f.review_state = 'unreviewed' AND NOT EXISTS (SELECT 1 FROM labels l WHERE l.frame_id = f.id"
        " AND NOT (l.source = 'aruco' AND l.status = 'auto')))");
    const QString where = includeDone ? QStringLiteral("f.detect_state <> 'done' OR %1").arg(untouched)
                                      : QStringLiteral("f.detect_state <> 'done'");
    QList<Frame> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT %1 FROM frames f WHERE %2 ORDER BY f.id").arg(frameColumns(), where));
    while (q.next())
        result.append(frameFromQuery(q));
    return result;
}

bool ProjectStore::writeDetection(const FrameDetection &d)
{
    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    QSqlQuery q(db);
    q.prepare(QStringLiteral(
        "UPDATE frames SET width = ?, height = ?, sharpness = ?, signature = ?, detect_state = ?,"
        " flags = ?, error = ?, rejected_candidates = ?,"
        " updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ?"));
    q.addBindValue(d.width);
    q.addBindValue(d.height);
    q.addBindValue(d.sharpness);
    q.addBindValue(d.signature);
    q.addBindValue(keyword(d.ok ? DetectState::Done : DetectState::Failed));
    q.addBindValue(notNull(d.flags.join(u',')));
    q.addBindValue(notNull(d.error));
    q.addBindValue(d.rejectedCandidates);
    q.addBindValue(d.frameId);
    if (!q.exec())
        return fail(q.lastError().text());
    if (q.numRowsAffected() != 1)
        return fail(QStringLiteral("frame %1 is not in the project").arg(d.frameId));

    // Replace only what the detector itself wrote before; people's labels stay.
    for (const char *sql : {"DELETE FROM labels WHERE frame_id = ? AND source = 'aruco' AND status = 'auto'",
                            "DELETE FROM ignored_markers WHERE frame_id = ?"}) {
        QSqlQuery del(db);
        del.prepare(QString::fromLatin1(sql));
        del.addBindValue(d.frameId);
        if (!del.exec())
            return fail(del.lastError().text());
    }
    QSqlQuery ins(db);
    ins.prepare(insertLabelSql);
    for (const Label &l : d.labels) {
        bindLabel(ins, d.frameId, l);
        if (!ins.exec())
            return fail(ins.lastError().text());
    }
    QSqlQuery ign(db);
    ign.prepare(QStringLiteral("INSERT INTO ignored_markers(frame_id, marker_id, x1, y1, x2, y2, x3, y3, x4, y4)"
                               " VALUES(?,?,?,?,?,?,?,?,?,?)"));
    for (const IgnoredMarker &m : d.ignored) {
        ign.addBindValue(d.frameId);
        ign.addBindValue(m.markerId);
        bindCorners(ign, m.corners);
        if (!ign.exec())
            return fail(ign.lastError().text());
    }
    return true;
}

bool ProjectStore::saveDetection(const FrameDetection &detection)
{
    return inTransaction([&] { return writeDetection(detection); });
}

bool ProjectStore::saveDetections(const QList<FrameDetection> &detections)
{
    return inTransaction([&] {
        for (const FrameDetection &d : detections)
            if (!writeDetection(d))
                return false;
        return true;
    });
}

QHash<QString, QString> ProjectStore::videoFrameFolders() const
{
    QHash<QString, QString> folders;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    if (!q.exec(QStringLiteral("SELECT group_key, min(path) FROM frames WHERE group_key LIKE 'video:%' GROUP BY group_key")))
        return folders;
    while (q.next())
        folders.insert(q.value(0).toString().mid(6), QFileInfo(absolutePath(q.value(1).toString())).absolutePath());
    return folders;
}

QList<FrameSignature> ProjectStore::signatures() const
{
    QList<FrameSignature> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT id, group_key, group_order, signature FROM frames ORDER BY id"));
    while (q.next())
        result.append({q.value(0).toLongLong(), q.value(1).toString(), q.value(2).toLongLong(),
                       q.value(3).toByteArray()});
    return result;
}

bool ProjectStore::setSequences(const QList<SequenceAssignment> &assignments)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("UPDATE frames SET sequence_id = ?, sequence_index = ? WHERE id = ?"));
        for (const SequenceAssignment &a : assignments) {
            q.addBindValue(a.sequenceId);
            q.addBindValue(a.index);
            q.addBindValue(a.frameId);
            if (!q.exec())
                return fail(q.lastError().text());
        }
        return true;
    });
}

QList<qint64> ProjectStore::frameIds(FrameFilter filter, FrameSort sort) const
{
    QList<qint64> ids;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT f.id FROM frames f WHERE %1 ORDER BY %2").arg(filterCondition(filter), sortClause(sort)));
    while (q.next())
        ids.append(q.value(0).toLongLong());
    return ids;
}

QList<Frame> ProjectStore::framesByIds(const QList<qint64> &ids) const
{
    if (ids.isEmpty())
        return {};
    QStringList idTexts;
    idTexts.reserve(ids.size());
    for (qint64 id : ids)
        idTexts.append(QString::number(id));
    QHash<qint64, Frame> found;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT %1, (SELECT count(*) FROM labels l WHERE l.frame_id = f.id AND l.status <> 'rejected')"
                          " FROM frames f WHERE f.id IN (%2)")
               .arg(frameColumns(), idTexts.join(u',')));
    while (q.next()) {
        Frame f = frameFromQuery(q);
        f.labelCount = q.value(13).toInt();
        found.insert(f.id, f);
    }
    QList<Frame> result;
    result.reserve(found.size());
    for (qint64 id : ids)
        if (auto it = found.constFind(id); it != found.cend())
            result.append(*it);
    return result;
}

namespace {
QList<int> countFilters(const QSqlDatabase &db)
{
    QStringList sums;
    for (int i = 0; i < kFrameFilterCount; ++i)
        sums << QStringLiteral("coalesce(sum(%1), 0)").arg(filterCondition(FrameFilter(i)));
    for (int i = 0; i < kFrameFilterCount; ++i)
        sums << QStringLiteral("coalesce(sum((%1) AND f.review_state <> 'unreviewed'), 0)").arg(filterCondition(FrameFilter(i)));
    QList<int> counts(2 * kFrameFilterCount, 0);
    QSqlQuery q(db);
    if (q.exec(QStringLiteral("SELECT %1 FROM frames f").arg(sums.join(u','))) && q.next())
        for (int i = 0; i < counts.size(); ++i)
            counts[i] = q.value(i).toInt();
    return counts;
}
} // namespace

QList<int> ProjectStore::filterCounts() const { return countFilters(QSqlDatabase::database(m_connectionName, false)); }

QList<int> ProjectStore::filterCountsOf(const QString &file)
{
    const QString name = QStringLiteral("markerlabel-counts-%1").arg(connectionCounter.fetchAndAddRelaxed(1));
    QList<int> counts(kFrameFilterCount, 0);
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name);
        db.setDatabaseName(file);
        db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=2000"));
        if (db.open())
            counts = countFilters(db);
        db.close();
    }
    QSqlDatabase::removeDatabase(name);
    return counts;
}

namespace {
Label labelFromQuery(const QSqlQuery &q)
{
    Label l;
    l.id = q.value(0).toLongLong();
    l.frameId = q.value(1).toLongLong();
    l.markerId = q.value(2).toInt();
    l.classIndex = q.value(3).toInt();
    l.corners = cornersFromQuery(q, 4);
    l.box = QRectF(q.value(12).toDouble(), q.value(13).toDouble(), q.value(14).toDouble(), q.value(15).toDouble());
    l.source = labelSourceFromString(q.value(16).toString()).value_or(LabelSource::Aruco);
    l.status = labelStatusFromString(q.value(17).toString()).value_or(LabelStatus::Auto);
    l.pass = q.value(18).toString();
    l.createdAt = q.value(19).toString();
    l.updatedAt = q.value(20).toString();
    return l;
}

const QString labelColumns = QStringLiteral(
    "id, frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
    " box_x, box_y, box_w, box_h, source, status, pass, created_at, updated_at");
} // namespace

std::optional<Label> ProjectStore::label(qint64 id) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT %1 FROM labels WHERE id = ?").arg(labelColumns));
    q.addBindValue(id);
    if (q.exec() && q.next())
        return labelFromQuery(q);
    return std::nullopt;
}

qint64 ProjectStore::insertLabel(const Label &label)
{
    qint64 id = 0;
    const bool ok = inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        // The common row, plus the id and creation time an undone delete brings back.
        q.prepare(QStringLiteral(
            "INSERT INTO labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
            " box_x, box_y, box_w, box_h, source, status, pass, id, created_at)"
            " VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?, coalesce(?, strftime('%Y-%m-%dT%H:%M:%fZ','now')))"));
        bindLabel(q, label.frameId, label);
        q.addBindValue(label.id > 0 ? QVariant(label.id) : QVariant());
        q.addBindValue(label.createdAt.isEmpty() ? QVariant() : QVariant(label.createdAt));
        if (!q.exec())
            return fail(q.lastError().text());
        id = q.lastInsertId().toLongLong();
        return true;
    });
    return ok ? id : 0;
}

bool ProjectStore::updateLabel(const Label &label)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral(
            "UPDATE labels SET marker_id = ?, class_index = ?, x1 = ?, y1 = ?, x2 = ?, y2 = ?, x3 = ?, y3 = ?,"
            " x4 = ?, y4 = ?, box_x = ?, box_y = ?, box_w = ?, box_h = ?, source = ?, status = ?, pass = ?,"
            " updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ?"));
        q.addBindValue(label.markerId);
        q.addBindValue(label.classIndex);
        bindCorners(q, label.corners);
        const QRectF box = boundingBox(label.corners);
        q.addBindValue(box.x());
        q.addBindValue(box.y());
        q.addBindValue(box.width());
        q.addBindValue(box.height());
        q.addBindValue(keyword(label.source));
        q.addBindValue(keyword(label.status));
        q.addBindValue(notNull(label.pass)); // undo restores the original read of a corrected label
        q.addBindValue(label.id);
        if (!q.exec())
            return fail(q.lastError().text());
        return q.numRowsAffected() == 1 || fail(QStringLiteral("label %1 is not in the project").arg(label.id));
    });
}

bool ProjectStore::deleteLabel(qint64 id)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("DELETE FROM labels WHERE id = ?"));
        q.addBindValue(id);
        if (!q.exec())
            return fail(q.lastError().text());
        return q.numRowsAffected() == 1 || fail(QStringLiteral("label %1 is not in the project").arg(id));
    });
}

bool ProjectStore::setReviewState(qint64 frameId, ReviewState state)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("UPDATE frames SET review_state = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now')"
                                 " WHERE id = ?"));
        q.addBindValue(keyword(state));
        q.addBindValue(frameId);
        if (!q.exec())
            return fail(q.lastError().text());
        return q.numRowsAffected() == 1 || fail(QStringLiteral("frame %1 is not in the project").arg(frameId));
    });
}

bool ProjectStore::createAtVersion(const QString &file, int version, QString *error)
{
    if (version < 1 || version > kSchemaVersion || QFileInfo::exists(file)) {
        if (error)
            *error = QStringLiteral("cannot create %1 at schema version %2").arg(file).arg(version);
        return false;
    }
    const QString name = QStringLiteral("markerlabel-create-%1").arg(connectionCounter.fetchAndAddRelaxed(1));
    bool ok = true;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), name);
        db.setDatabaseName(file);
        ok = db.open();
        QSqlQuery q(db);
        for (int v = 0; ok && v < version; ++v)
            for (const QString &statement : migrations[v])
                ok = ok && q.exec(statement);
        ok = ok && q.exec(QStringLiteral("PRAGMA application_id=%1").arg(kApplicationId))
             && q.exec(QStringLiteral("PRAGMA user_version=%1").arg(version));
        if (!ok && error)
            *error = q.lastError().text();
        db.close();
    }
    QSqlDatabase::removeDatabase(name);
    return ok;
}

bool ProjectStore::setSplits(const QHash<qint64, QString> &splits)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("UPDATE frames SET split = ? WHERE id = ?"));
        for (auto it = splits.cbegin(); it != splits.cend(); ++it) {
            q.addBindValue(notNull(it.value()));
            q.addBindValue(it.key());
            if (!q.exec())
                return fail(q.lastError().text());
        }
        return true;
    });
}

bool ProjectStore::addImportedFrame(const NewFrame &frame, int width, int height, ReviewState state,
                                    const QString &split, const QList<Label> &labels, qint64 *frameId)
{
    return inTransaction([&] {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QSqlQuery q(db);
        q.prepare(QStringLiteral("INSERT INTO frames(path, display_name, group_key, group_order, width, height,"
                                 " review_state, detect_state, split) VALUES(?, ?, ?, ?, ?, ?, ?, 'done', ?)"));
        q.addBindValue(storedPath(frame.absolutePath));
        q.addBindValue(notNull(frame.displayName));
        q.addBindValue(notNull(frame.groupKey));
        q.addBindValue(frame.groupOrder);
        q.addBindValue(width);
        q.addBindValue(height);
        q.addBindValue(keyword(state));
        q.addBindValue(notNull(split));
        if (!q.exec())
            return fail(q.lastError().text());
        const qint64 id = q.lastInsertId().toLongLong();
        if (frameId)
            *frameId = id;
        FrameDetection d;
        d.frameId = id;
        d.ok = true;
        d.width = width;
        d.height = height;
        d.labels = labels;
        return writeDetection(d); // the same label rows auto-annotation writes
    });
}

qint64 ProjectStore::predictionSet(const QString &method, const QString &fingerprint)
{
    qint64 id = 0;
    inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral("INSERT OR IGNORE INTO prediction_sets(method, fingerprint) VALUES(?, ?)"));
        q.addBindValue(method);
        q.addBindValue(fingerprint);
        if (!q.exec())
            return fail(q.lastError().text());
        q.prepare(QStringLiteral("SELECT id FROM prediction_sets WHERE method = ? AND fingerprint = ?"));
        q.addBindValue(method);
        q.addBindValue(fingerprint);
        if (!q.exec() || !q.next())
            return fail(q.lastError().text());
        id = q.value(0).toLongLong();
        return true;
    });
    return id;
}

QSet<qint64> ProjectStore::framesWithPredictions(qint64 setId) const
{
    QSet<qint64> ids;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT frame_id FROM prediction_frames WHERE set_id = ?"));
    q.addBindValue(setId);
    q.exec();
    while (q.next())
        ids.insert(q.value(0).toLongLong());
    return ids;
}

bool ProjectStore::savePredictions(qint64 setId, const QHash<qint64, QList<Detection>> &detections)
{
    return inTransaction([&] {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QSqlQuery mark(db), del(db), ins(db);
        mark.prepare(QStringLiteral("INSERT OR IGNORE INTO prediction_frames(set_id, frame_id) VALUES(?, ?)"));
        del.prepare(QStringLiteral("DELETE FROM predictions WHERE set_id = ? AND frame_id = ?"));
        ins.prepare(QStringLiteral("INSERT INTO predictions(set_id, frame_id, marker_id, x, y, w, h, confidence) VALUES(?,?,?,?,?,?,?,?)"));
        for (auto it = detections.cbegin(); it != detections.cend(); ++it) {
            for (QSqlQuery *q : {&mark, &del}) {
                q->addBindValue(setId);
                q->addBindValue(it.key());
                if (!q->exec())
                    return fail(q->lastError().text());
            }
            for (const Detection &d : it.value()) {
                ins.addBindValue(setId);
                ins.addBindValue(it.key());
                ins.addBindValue(d.markerId);
                ins.addBindValue(d.box.x());
                ins.addBindValue(d.box.y());
                ins.addBindValue(d.box.width());
                ins.addBindValue(d.box.height());
                ins.addBindValue(d.confidence);
                if (!ins.exec())
                    return fail(ins.lastError().text());
            }
        }
        return true;
    });
}

QHash<qint64, QList<Detection>> ProjectStore::predictions(qint64 setId) const
{
    QHash<qint64, QList<Detection>> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.prepare(QStringLiteral("SELECT frame_id FROM prediction_frames WHERE set_id = ?"));
    q.addBindValue(setId);
    q.exec();
    while (q.next())
        result.insert(q.value(0).toLongLong(), {});
    q.prepare(QStringLiteral("SELECT frame_id, marker_id, x, y, w, h, confidence FROM predictions WHERE set_id = ?"));
    q.addBindValue(setId);
    q.exec();
    while (q.next())
        result[q.value(0).toLongLong()].append(
            {q.value(1).toInt(), QRectF(q.value(2).toDouble(), q.value(3).toDouble(), q.value(4).toDouble(), q.value(5).toDouble()),
             q.value(6).toDouble()});
    return result;
}

bool ProjectStore::replaceSuggestions(const QList<qint64> &stale, const QList<Label> &fresh,
                                      const QHash<qint64, QStringList> &addFlags)
{
    return inTransaction([&] {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QSqlQuery del(db);
        del.prepare(QStringLiteral("DELETE FROM labels WHERE id = ?"));
        for (qint64 id : stale) {
            del.addBindValue(id);
            if (!del.exec())
                return fail(del.lastError().text());
        }
        QSqlQuery ins(db);
        ins.prepare(insertLabelSql);
        for (const Label &l : fresh) {
            bindLabel(ins, l.frameId, l);
            if (!ins.exec())
                return fail(ins.lastError().text());
        }
        QSqlQuery flags(db);
        for (auto it = addFlags.cbegin(); it != addFlags.cend(); ++it) {
            const std::optional<Frame> f = frame(it.key());
            if (!f)
                continue;
            QStringList all = f->flags;
            if (!all.contains(QLatin1String(flag::NeedsReview)))
                all.prepend(QLatin1String(flag::NeedsReview));
            for (const QString &fl : it.value())
                if (!all.contains(fl))
                    all << fl;
            flags.prepare(QStringLiteral("UPDATE frames SET flags = ? WHERE id = ?"));
            flags.addBindValue(all.join(u','));
            flags.addBindValue(it.key());
            if (!flags.exec())
                return fail(flags.lastError().text());
        }
        return true;
    });
}

QList<Label> ProjectStore::labels(qint64 frameId) const
{
    QList<Label> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT %1 FROM labels WHERE frame_id = ? ORDER BY id").arg(labelColumns));
    q.addBindValue(frameId);
    q.exec();
    while (q.next())
        result.append(labelFromQuery(q));
    return result;
}

QHash<qint64, QList<Label>> ProjectStore::labelsByFrame() const
{
    QHash<qint64, QList<Label>> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT %1 FROM labels ORDER BY frame_id, id").arg(labelColumns));
    while (q.next()) {
        Label l = labelFromQuery(q);
        result[l.frameId].append(l);
    }
    return result;
}

QList<IgnoredMarker> ProjectStore::ignoredMarkers(qint64 frameId) const
{
    QList<IgnoredMarker> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT marker_id, x1, y1, x2, y2, x3, y3, x4, y4 FROM ignored_markers"
                             " WHERE frame_id = ? ORDER BY id"));
    q.addBindValue(frameId);
    q.exec();
    while (q.next())
        result.append({q.value(0).toInt(), cornersFromQuery(q, 1)});
    return result;
}

bool ProjectStore::mergeFrom(const QString &file, MergeSummary *summary, QString *error)
{
    auto failed = [&](const QString &message) {
        m_lastError = message;
        if (error)
            *error = message;
        return false;
    };
    if (!isOpen())
        return failed(QStringLiteral("no project is open"));
    const QString partPath = QFileInfo(file).absoluteFilePath();
    if (partPath == m_filePath)
        return failed(QStringLiteral("%1 cannot be merged into itself").arg(partPath));
    // A shard still being written would be copied half-way. A shared lock, so a read-only shard is fine.
    FileLock partLock;
    const FileLock::Result partLocked = partLock.lockShared(partPath);
    if (partLocked == FileLock::Result::Busy)
        return failed(QStringLiteral("%1 is still open for writing in another MarkerLabel process; merge it when that has finished")
                          .arg(partPath));
    if (partLocked == FileLock::Result::CannotOpen)
        return failed(QStringLiteral("cannot read %1: %2").arg(partPath, QString::fromLocal8Bit(std::strerror(partLock.errorCode()))));

    // Opening it checks that it is a project of this schema version.
    MergeSummary merged;
    QHash<qint64, QString> rebased; // part frame id -> path stored in this project
    {
        ProjectStore part;
        QString openError;
        if (!part.open(partPath, OpenMode::ReadOnly, &openError))
            return failed(openError);
        merged.shard = part.setting(QStringLiteral("shard")).value_or(QString());
        for (const QString &key : {QStringLiteral("marker_set"), QStringLiteral("detector")}) {
            const std::optional<QString> theirs = part.setting(key);
            const std::optional<QString> ours = setting(key);
            if (!theirs)
                continue;
            if (!ours) {
                if (!setSetting(key, *theirs))
                    return failed(m_lastError);
            } else if (QJsonDocument::fromJson(ours->toUtf8()) != QJsonDocument::fromJson(theirs->toUtf8())) {
                return failed(QStringLiteral("%1 was annotated with a different %2 than %3; merge only shards of one run")
                                  .arg(partPath, key == QLatin1String("detector") ? QStringLiteral("detector configuration")
                                                                                  : QStringLiteral("marker set"),
                                       m_filePath));
            }
        }
        QSqlQuery q(QSqlDatabase::database(part.m_connectionName, false));
        if (!q.exec(QStringLiteral("SELECT id, path FROM frames")))
            return failed(QStringLiteral("%1: %2").arg(partPath, q.lastError().text()));
        while (q.next())
            rebased.insert(q.value(0).toLongLong(), storedPath(part.absolutePath(q.value(1).toString())));
    }

    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    QSqlQuery q(db);
    q.prepare(QStringLiteral("ATTACH DATABASE ? AS part"));
    // A shard in a folder nobody can write in (an archive, a read-only mount) has no writer and
    // no room for SQLite's -shm file: attach it as immutable.
    if (QFileInfo(QFileInfo(partPath).absolutePath()).isWritable())
        q.addBindValue(partPath);
    else
        q.addBindValue(QStringLiteral("file:%1?immutable=1").arg(QString::fromUtf8(QUrl::toPercentEncoding(partPath, "/"))));
    if (!q.exec())
        return failed(QStringLiteral("cannot read %1: %2").arg(partPath, q.lastError().text()));
    const bool ok = inTransaction([&] {
        QSqlQuery w(db);
        auto run = [&](const QString &sql) { return w.exec(sql) || fail(QStringLiteral("%1: %2").arg(partPath, w.lastError().text())); };
        if (!run(QStringLiteral("CREATE TEMP TABLE merge_map (old_id INTEGER PRIMARY KEY, path TEXT NOT NULL, new_id INTEGER)")))
            return false;
        w.prepare(QStringLiteral("INSERT INTO merge_map(old_id, path) VALUES(?, ?)"));
        for (auto it = rebased.cbegin(); it != rebased.cend(); ++it) {
            w.addBindValue(it.key());
            w.addBindValue(it.value());
            if (!w.exec())
                return fail(w.lastError().text());
        }
        if (!run(QStringLiteral("DELETE FROM merge_map WHERE path IN (SELECT path FROM main.frames)")))
            return false;
        merged.duplicates = int(rebased.size());
        // Sequences are rebuilt over all shards afterwards, so none are copied.
        if (!run(QStringLiteral(
                "INSERT INTO main.frames(path, display_name, group_key, group_order, width, height, sharpness, signature,"
                " review_state, detect_state, flags, error, rejected_candidates, split, created_at, updated_at)"
                " SELECT m.path, f.display_name, f.group_key, f.group_order, f.width, f.height, f.sharpness, f.signature,"
                " f.review_state, f.detect_state, f.flags, f.error, f.rejected_candidates, f.split, f.created_at, f.updated_at"
                " FROM part.frames f JOIN merge_map m ON m.old_id = f.id ORDER BY f.id")))
            return false;
        merged.frames = w.numRowsAffected();
        merged.duplicates -= merged.frames;
        if (!run(QStringLiteral("UPDATE merge_map SET new_id = (SELECT id FROM main.frames f WHERE f.path = merge_map.path)")))
            return false;
        if (!run(QStringLiteral(
                "INSERT INTO main.labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
                " box_x, box_y, box_w, box_h, source, status, pass, created_at, updated_at)"
                " SELECT m.new_id, l.marker_id, l.class_index, l.x1, l.y1, l.x2, l.y2, l.x3, l.y3, l.x4, l.y4,"
                " l.box_x, l.box_y, l.box_w, l.box_h, l.source, l.status, l.pass, l.created_at, l.updated_at"
                " FROM part.labels l JOIN merge_map m ON m.old_id = l.frame_id ORDER BY l.id")))
            return false;
        merged.labels = w.numRowsAffected();
        return run(QStringLiteral(
                   "INSERT INTO main.ignored_markers(frame_id, marker_id, x1, y1, x2, y2, x3, y3, x4, y4)"
                   " SELECT m.new_id, i.marker_id, i.x1, i.y1, i.x2, i.y2, i.x3, i.y3, i.x4, i.y4"
                   " FROM part.ignored_markers i JOIN merge_map m ON m.old_id = i.frame_id ORDER BY i.id"))
            && run(QStringLiteral("DROP TABLE merge_map"));
    });
    QSqlQuery(db).exec(QStringLiteral("DROP TABLE IF EXISTS temp.merge_map"));
    QSqlQuery(db).exec(QStringLiteral("DETACH DATABASE part"));
    if (!ok)
        return failed(m_lastError);
    if (summary)
        *summary = merged;
    return true;
}

ProjectCounts ProjectStore::counts() const
{
    ProjectCounts c;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.exec(QStringLiteral(
        "SELECT count(*), sum(detect_state = 'pending'), sum(detect_state = 'done'),"
        " sum(detect_state = 'failed'), sum(instr(',' || flags || ',', ',needs_review,') > 0 AND review_state = 'unreviewed'),"
        " count(DISTINCT nullif(sequence_id, 0)),"
        " (SELECT count(*) FROM labels), (SELECT count(*) FROM ignored_markers) FROM frames"));
    if (q.next()) {
        c.frames = q.value(0).toInt();
        c.pending = q.value(1).toInt();
        c.done = q.value(2).toInt();
        c.failed = q.value(3).toInt();
        c.needsReview = q.value(4).toInt();
        c.sequences = q.value(5).toInt();
        c.labels = q.value(6).toInt();
        c.ignoredMarkers = q.value(7).toInt();
    }
    return c;
}

bool ProjectStore::integrityCheck(QString *error) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    if (!q.exec(QStringLiteral("PRAGMA integrity_check")) || !q.next()) {
        if (error)
            *error = q.lastError().text();
        return false;
    }
    const QString result = q.value(0).toString();
    if (result != QLatin1String("ok")) {
        if (error)
            *error = result;
        return false;
    }
    return true;
}

} // namespace markerlabel
