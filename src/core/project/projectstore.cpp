#include "project/projectstore.h"

#include "files/filelock.h"
#include "files/regularfile.h"
#include "project/storesql.h"

#include <QAtomicInteger>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QStorageInfo>
#include <QUrl>
#include <QVariant>

#include <cerrno>
#include <climits>
#include <cstring>
// The store's lifecycle: open (lock, checks, migration), close, settings, counts, integrity.
// Frames, labels, the schema, the prediction cache and merging have files of their own.

namespace markerlabel {

using namespace storesql;

ProjectStore::ProjectStore()
    : m_connectionName(
          QStringLiteral("markerlabel-%1").arg(connectionCounter.fetchAndAddRelaxed(1)))
{}

ProjectStore::~ProjectStore()
{
    close();
}

bool ProjectStore::isOpen() const
{
    return QSqlDatabase::contains(m_connectionName) &&
           QSqlDatabase::database(m_connectionName, false).isOpen();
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

int primaryCode(const QSqlError &e)
{
    return e.nativeErrorCode().toInt() & 0xff;
}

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
        return QStringLiteral("cannot open project %1: the disk is full (%2); the project itself "
                              "was not changed")
            .arg(path, e.text());
    switch (primaryCode(e)) {
    case kSqliteFull:
        return QStringLiteral("cannot open project %1: the disk is full (%2); the project itself "
                              "was not changed")
            .arg(path, e.text());
    case kSqliteReadOnly:
    case kSqliteCantOpen:
        return QStringLiteral("cannot open project %1 for writing: %2 or the file is read-only or "
                              "not accessible (%3)")
            .arg(path, dir, e.text());
    case kSqliteIoError:
        return QStringLiteral("cannot open project %1: input/output error (%2); the disk may be "
                              "full or failing")
            .arg(path, e.text());
    case kSqliteCorrupt:
    case kSqliteNotADatabase:
        return QStringLiteral(
                   "project %1 is damaged or not an SQLite file (%2); it was not changed")
            .arg(path, e.text());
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
        return QStringLiteral("project %1 is open in another process (a MarkerLabel writing to it, "
                              "perhaps under "
                              "another name or link); close it first")
            .arg(path);
    switch (lock.errorCode()) {
    case EACCES:
    case EPERM:
    case EROFS:
        return QFileInfo::exists(path)
                   ? QStringLiteral("project %1 is read-only (no write permission on the file or "
                                    "its folder %2): it can "
                                    "be read (summary, report) but not changed")
                         .arg(path, dir)
                   : QStringLiteral("cannot create project %1: no write permission in %2")
                         .arg(path, dir);
    case ENOSPC:
    case EDQUOT:
        return QStringLiteral("cannot create project %1: the disk is full").arg(path);
    default:
        return QStringLiteral("cannot open project %1: %2")
            .arg(path, QString::fromLocal8Bit(std::strerror(lock.errorCode())));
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
    // One spelling: the project with its links resolved. Frames are stored relative to its real
    // folder (as inputs are read by their real paths), so the project opens alike under any name
    // and moves with its folder; a link and its target share one -wal and -shm.
    const QString folder = QFileInfo(info.absolutePath()).canonicalFilePath();
    m_filePath = info.exists()      ? info.canonicalFilePath()
                 : folder.isEmpty() ? info.absoluteFilePath()
                                    : QDir(folder).filePath(info.fileName());
    const QString database = m_filePath;
    databasePath = database;
    // SQLite and MarkerLabel keep files beside the project under its name plus a suffix (-wal,
    // -journal, .frames, .v9.bak): the name must leave room for the longest.
    constexpr int kLongestSuffix = 8; // "-journal"
    if (const qsizetype bytes = QFileInfo(m_filePath).fileName().toUtf8().size();
        bytes > NAME_MAX - kLongestSuffix)
        return failed(QStringLiteral("project %1: its name is %2 bytes; a project's file name may "
                                     "have at most %3, for the files kept beside it (-wal, "
                                     "-journal, .frames)")
                          .arg(m_filePath)
                          .arg(bytes)
                          .arg(NAME_MAX - kLongestSuffix));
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

    if (mode == OpenMode::ReadOnly)
        return openReadOnly(database, dirInfo.absoluteFilePath(), &message) || failed(message);
    // One writer per file, whatever name or link it is reached by.
    m_lock = std::make_unique<FileLock>();
    const FileLock::Result locked =
        m_lock->lockExclusive(database, mode == OpenMode::CreateIfMissing);
    if (locked != FileLock::Result::Locked)
        return failed(lockFailure(m_filePath, *m_lock, locked));
    removeOnFailure = m_lock->created();

    if (!openForWriting(database, dirInfo.absoluteFilePath(), &message))
        return failed(message);
    return true;
}

namespace {
bool failWith(QString *message, const QString &text)
{
    *message = text;
    return false;
}
} // namespace

// A second, read-only connection: no lock, nothing written, the current schema only.
bool ProjectStore::openReadOnly(const QString &database, const QString &folder, QString *message)
{
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
    // In a folder nobody can write in, no writer can exist, and SQLite could not make the
    // -shm file a WAL reader needs: read the file as immutable.
    const bool folderWritable = QFileInfo(folder).isWritable();
    if (folderWritable) {
        db.setDatabaseName(database);
        db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_BUSY_TIMEOUT=5000"));
    } else {
        db.setDatabaseName(QStringLiteral("file:%1?immutable=1")
                               .arg(QString::fromUtf8(QUrl::toPercentEncoding(database, "/"))));
        db.setConnectOptions(
            QStringLiteral("QSQLITE_OPEN_READONLY;QSQLITE_OPEN_URI;QSQLITE_BUSY_TIMEOUT=5000"));
    }
    if (!db.open())
        return failWith(
            message,
            QStringLiteral("cannot read project %1: %2").arg(m_filePath, db.lastError().text()));
    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
        return failWith(message, openFailure(m_filePath, q.lastError()));
    if (q.value(0).toInt() != kSchemaVersion)
        return failWith(
            message,
            QStringLiteral("project %1 is not at schema version %2; open it for writing once first")
                .arg(m_filePath)
                .arg(kSchemaVersion));
    return true;
}

// The writer's connection: the file's header checked, an older schema backed up and migrated.
bool ProjectStore::openForWriting(const QString &database, const QString &folder, QString *message)
{
    QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
    db.setDatabaseName(database);
    db.setConnectOptions(
        QStringLiteral("QSQLITE_BUSY_TIMEOUT=5000;QSQLITE_OPEN_URI")); // URIs for ATTACH (merge)
    if (!db.open())
        return failWith(message, openFailure(m_filePath, db.lastError()));

    int version = 0;
    if (!checkHeader(db, &version, message))
        return false;
    // A damaged page would be read as if sound (rows missing, labels lost on export) and written
    // over: check before anything is written.
    if (version > 0 && m_verifyOnOpen && !quickCheck(message))
        return failWith(
            message,
            QStringLiteral(
                "project %1 is damaged (SQLite reports: %2); it was not changed. Restore a "
                "backup, or recover what is readable with: sqlite3 %1 .recover")
                .arg(m_filePath, *message));

    if (version > 0 && version < kSchemaVersion) {
        // Keep the old file as it was, in case the user needs an older MarkerLabel again.
        m_migrationBackup = QStringLiteral("%1.v%2.bak").arg(m_filePath).arg(version);
        QSqlQuery backup(db);
        QFile::remove(m_migrationBackup);
        if (!backup.exec(QStringLiteral("VACUUM INTO '%1'")
                             .arg(QString(m_migrationBackup).replace(u'\'', QStringLiteral("''")))))
            return failWith(message, QStringLiteral("cannot back up %1 before migrating it: %2")
                                         .arg(m_filePath, backup.lastError().text()));
    }

    QSqlQuery q(db);
    for (const char *pragma :
         {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=NORMAL", "PRAGMA foreign_keys=ON"}) {
        if (!q.exec(QString::fromLatin1(pragma)))
            return failWith(message, openFailure(m_filePath, q.lastError()));
        q.finish();
    }
    if (!createOrMigrate(version, message))
        return failWith(
            message,
            primaryCode(db.lastError()) == kSqliteFull ||
                    message->contains(QLatin1String("full")) || diskFull(folder)
                ? QStringLiteral("cannot set up project %1: the disk is full (%2)")
                      .arg(m_filePath, *message)
                : QStringLiteral("cannot set up project %1: %2").arg(m_filePath, *message));
    return true;
}

// The schema version and application id say whether the file is a MarkerLabel project this
// build can open; an empty file becomes one.
bool ProjectStore::checkHeader(QSqlDatabase &db, int *schemaVersion, QString *message)
{
    QSqlQuery q(db);
    if (!q.exec(QStringLiteral("PRAGMA user_version")) || !q.next())
        return failWith(message, openFailure(m_filePath, q.lastError()));
    const int version = *schemaVersion = q.value(0).toInt();
    q.exec(QStringLiteral("PRAGMA application_id"));
    const qint32 appId = q.next() ? q.value(0).toInt() : 0;
    q.finish();
    if (version > kSchemaVersion)
        return failWith(
            message, QStringLiteral(
                         "project %1 has schema version %2, newer than this MarkerLabel reads (%3);"
                         " update MarkerLabel. The file was not changed.")
                         .arg(m_filePath)
                         .arg(version)
                         .arg(kSchemaVersion));
    if (version > 0 && appId != kApplicationId)
        return failWith(
            message,
            QStringLiteral("%1 is an SQLite file but not a MarkerLabel project; left unchanged")
                .arg(m_filePath));
    if (version == 0) {
        q.exec(QStringLiteral("SELECT count(*) FROM sqlite_master"));
        if (q.next() && q.value(0).toInt() > 0)
            return failWith(
                message,
                QStringLiteral("%1 is an SQLite file but not a MarkerLabel project; left unchanged")
                    .arg(m_filePath));
        q.finish();
    }
    return true;
}

bool ProjectStore::isProjectFile(const QString &file)
{
    const QFileInfo info(file);
    if (!info.isFile())
        return false;
    if (info.size() == 0)
        return info.suffix().compare(QLatin1String("mlproj"), Qt::CaseInsensitive) == 0;
    QFile f;
    QString problem;
    if (!openRegularFile(file, f, &problem))
        return false;
    const QByteArray head = f.read(100);
    if (head.size() < 72 || !head.startsWith(QByteArray("SQLite format 3\0", 16)))
        return false;
    const quint32 id = (quint32(uchar(head[68])) << 24) | (quint32(uchar(head[69])) << 16) |
                       (quint32(uchar(head[70])) << 8) | quint32(uchar(head[71]));
    return id == quint32(kApplicationId);
}

QString ProjectStore::verifyFile(const QString &file)
{
    ProjectStore reader;
    QString error;
    if (!reader.open(file, OpenMode::ReadOnly, &error))
        return error;
    if (!reader.quickCheck(&error))
        return QStringLiteral("project %1 is damaged (SQLite reports: %2). It was closed; restore "
                              "a backup, or recover "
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
    *error = problems.isEmpty() ? QStringLiteral("no answer from quick_check")
                                : problems.join(QStringLiteral("; "));
    return false;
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

QDir ProjectStore::projectDir() const
{
    return QFileInfo(m_filePath).absoluteDir();
}

QString ProjectStore::framesDir() const
{
    return m_filePath + QStringLiteral(".frames");
}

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
    return setSetting(
        QStringLiteral("detector"),
        QString::fromUtf8(QJsonDocument(config.toJson()).toJson(QJsonDocument::Compact)));
}

bool ProjectStore::setMarkerSet(const MarkerSet &markers)
{
    return setSetting(
        QStringLiteral("marker_set"),
        QString::fromUtf8(QJsonDocument(markers.toJson()).toJson(QJsonDocument::Compact)));
}

ProjectCounts ProjectStore::counts() const
{
    ProjectCounts c;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.exec(QStringLiteral(
        "SELECT count(*), sum(detect_state = 'pending'), sum(detect_state = 'done'),"
        " sum(detect_state = 'failed'), sum(instr(',' || flags || ',', ',needs_review,') > 0 AND "
        "review_state = 'unreviewed'),"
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
