#include "project/storesql.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// Merging another project (a shard of a parallel run) into this one.

namespace markerlabel {

using namespace storesql;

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
    // A shard still being written would be copied half-way. A shared lock, so a read-only shard is
    // fine.
    FileLock partLock;
    const FileLock::Result partLocked = partLock.lockShared(partPath);
    if (partLocked == FileLock::Result::Busy)
        return failed(QStringLiteral("%1 is still open for writing in another MarkerLabel process; "
                                     "merge it when that has finished")
                          .arg(partPath));
    if (partLocked == FileLock::Result::CannotOpen)
        return failed(
            QStringLiteral("cannot read %1: %2")
                .arg(partPath, QString::fromLocal8Bit(std::strerror(partLock.errorCode()))));

    MergeSummary merged;
    QHash<qint64, QString> rebased; // part frame id -> path stored in this project
    QList<Source> sources;          // the part's, absolute
    if (!readPart(partPath, &merged, &rebased, &sources))
        return failed(m_lastError);
    QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    const bool ok = attachPart(db, partPath) && copyPart(db, partPath, rebased, sources, &merged);
    QSqlQuery(db).exec(QStringLiteral("DROP TABLE IF EXISTS temp.merge_map"));
    QSqlQuery(db).exec(QStringLiteral("DETACH DATABASE part"));
    if (!ok)
        return failed(m_lastError);
    if (summary)
        *summary = merged;
    return true;
}

// Opening the part checks that it is a project of this schema version; its marker set and
// detector must be ours (or become ours in an empty project).
bool ProjectStore::readPart(const QString &partPath, MergeSummary *merged,
                            QHash<qint64, QString> *rebased, QList<Source> *sources)
{
    ProjectStore part;
    QString openError;
    if (!part.open(partPath, OpenMode::ReadOnly, &openError))
        return fail(openError);
    merged->shard = part.setting(QStringLiteral("shard")).value_or(QString());
    for (const QString &key : {QStringLiteral("marker_set"), QStringLiteral("detector")}) {
        const std::optional<QString> theirs = part.setting(key);
        const std::optional<QString> ours = setting(key);
        if (!theirs)
            continue;
        if (!ours) {
            if (!setSetting(key, *theirs))
                return false;
        } else if (QJsonDocument::fromJson(ours->toUtf8()) !=
                   QJsonDocument::fromJson(theirs->toUtf8())) {
            return fail(QStringLiteral("%1 was annotated with a different %2 than %3; merge "
                                       "only shards of one run")
                            .arg(partPath,
                                 key == QLatin1String("detector")
                                     ? QStringLiteral("detector configuration")
                                     : QStringLiteral("marker set"),
                                 m_filePath));
        }
    }
    // A part is checked whole before anything is taken: a frame outside the part's own sources
    // (a path leading elsewhere on this machine) or of no size (its labels would not normalise)
    // refuses it, naming the frame.
    *sources = part.sources();
    for (const Source &s : std::as_const(*sources))
        merged->sourcePaths << s.path;
    QSqlQuery q(QSqlDatabase::database(part.m_connectionName, false));
    q.setForwardOnly(true);
    if (!q.exec(QStringLiteral("SELECT id, path, width, height, detect_state,"
                               " (SELECT count(*) FROM labels l WHERE l.frame_id = f.id),"
                               " file_size, file_hash FROM frames f")))
        return fail(QStringLiteral("%1: %2").arg(partPath, q.lastError().text()));
    while (q.next()) {
        const QString path = part.absolutePath(q.value(1).toString());
        if (!part.isInsideSources(path, *sources))
            return fail(QStringLiteral("%1: frame %2 lies outside the part's own inputs and frames "
                                       "folder; the part is damaged or was not made by "
                                       "MarkerLabel, so nothing was merged")
                            .arg(partPath, q.value(1).toString()));
        const bool sized = q.value(2).toInt() > 0 && q.value(3).toInt() > 0;
        if (!sized &&
            (q.value(4).toString() == keyword(DetectState::Done) || q.value(5).toInt() > 0))
            return fail(QStringLiteral("%1: frame %2 is annotated but has no size (%3x%4); the "
                                       "part is damaged, so nothing was merged")
                            .arg(partPath, q.value(1).toString(), q.value(2).toString(),
                                 q.value(3).toString()));
        // An annotated frame always has its image's identity: without it the export could not
        // tell the image it labels from whatever lies at its path.
        if (q.value(4).toString() == keyword(DetectState::Done) &&
            (q.value(6).toLongLong() < 0 || q.value(7).toString().isEmpty()))
            return fail(QStringLiteral("%1: frame %2 is annotated but has no record of its image's "
                                       "content; the part is damaged, so nothing was merged")
                            .arg(partPath, q.value(1).toString()));
        rebased->insert(q.value(0).toLongLong(), storedPath(path));
    }
    return true;
}

bool ProjectStore::attachPart(QSqlDatabase &db, const QString &partPath)
{
    QSqlQuery q(db);
    q.prepare(QStringLiteral("ATTACH DATABASE ? AS part"));
    // A shard in a folder nobody can write in (an archive, a read-only mount) has no writer and
    // no room for SQLite's -shm file: attach it as immutable.
    if (QFileInfo(QFileInfo(partPath).absolutePath()).isWritable())
        q.addBindValue(partPath);
    else
        q.addBindValue(QStringLiteral("file:%1?immutable=1")
                           .arg(QString::fromUtf8(QUrl::toPercentEncoding(partPath, "/"))));
    if (!q.exec())
        return fail(QStringLiteral("cannot read %1: %2").arg(partPath, q.lastError().text()));
    return true;
}

// The part's frames not already here, with their labels and ignored markers, in one transaction.
bool ProjectStore::copyPart(QSqlDatabase &db, const QString &partPath,
                            const QHash<qint64, QString> &rebased, const QList<Source> &sources,
                            MergeSummary *merged)
{
    return inTransaction([&] {
        if (!writeSources(sources))
            return false;
        QSqlQuery w(db);
        auto run = [&](const QString &sql) {
            return w.exec(sql) ||
                   fail(QStringLiteral("%1: %2").arg(partPath, w.lastError().text()));
        };
        if (!run(QStringLiteral("CREATE TEMP TABLE merge_map (old_id INTEGER PRIMARY KEY, path "
                                "TEXT NOT NULL, new_id INTEGER)")))
            return false;
        w.prepare(QStringLiteral("INSERT INTO merge_map(old_id, path) VALUES(?, ?)"));
        for (auto it = rebased.cbegin(); it != rebased.cend(); ++it) {
            w.addBindValue(it.key());
            w.addBindValue(it.value());
            if (!w.exec())
                return fail(w.lastError().text());
        }
        if (!run(QStringLiteral(
                "DELETE FROM merge_map WHERE path IN (SELECT path FROM main.frames)")))
            return false;
        // The same image from a copy of a folder or bag another part read: a still by its bytes
        // alone; a video or bag frame by its bytes at the same place in the same recording (a
        // robot standing still records identical frames at different times, all of them kept).
        if (!run(QStringLiteral(
                "DELETE FROM merge_map WHERE old_id IN (SELECT f.id FROM part.frames f"
                " WHERE f.file_hash <> '' AND EXISTS (SELECT 1 FROM main.frames x"
                " WHERE x.file_hash = f.file_hash AND x.file_size = f.file_size"
                " AND ((f.group_key NOT LIKE 'video:%' AND f.group_key NOT LIKE 'bag:%')"
                " OR (x.group_key = f.group_key AND x.group_order = f.group_order))))")))
            return false;
        merged->duplicates = int(rebased.size());
        // Sequences are rebuilt over all shards afterwards, so none are copied.
        if (!run(QStringLiteral(
                "INSERT INTO main.frames(path, display_name, group_key, group_order, width, "
                "height, sharpness, signature,"
                " review_state, detect_state, flags, error, rejected_candidates, split, "
                "created_at, updated_at, bag, bag_topic, bag_time_ns, bag_stamp_ns, bag_frame_id,"
                " file_size, file_mtime_ns, file_hash)"
                " SELECT m.path, f.display_name, f.group_key, f.group_order, f.width, f.height, "
                "f.sharpness, f.signature,"
                " f.review_state, f.detect_state, f.flags, f.error, f.rejected_candidates, "
                "f.split, f.created_at, f.updated_at, f.bag, f.bag_topic, f.bag_time_ns,"
                " f.bag_stamp_ns, f.bag_frame_id, f.file_size, f.file_mtime_ns, f.file_hash"
                " FROM part.frames f JOIN merge_map m ON m.old_id = f.id ORDER BY f.id")))
            return false;
        merged->frames = w.numRowsAffected();
        merged->duplicates -= merged->frames;
        if (!run(QStringLiteral("UPDATE merge_map SET new_id = (SELECT id FROM main.frames f WHERE "
                                "f.path = merge_map.path)")))
            return false;
        if (!run(QStringLiteral(
                "INSERT INTO main.labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, "
                "x4, y4,"
                " box_x, box_y, box_w, box_h, source, status, pass, created_at, updated_at, model,"
                " confidence, model_check, model_sha256)"
                " SELECT m.new_id, l.marker_id, l.class_index, l.x1, l.y1, l.x2, l.y2, l.x3, l.y3, "
                "l.x4, l.y4,"
                " l.box_x, l.box_y, l.box_w, l.box_h, l.source, l.status, l.pass, l.created_at, "
                "l.updated_at, l.model, l.confidence, l.model_check, l.model_sha256"
                " FROM part.labels l JOIN merge_map m ON m.old_id = l.frame_id ORDER BY l.id")))
            return false;
        merged->labels = w.numRowsAffected();
        return run(QStringLiteral(
                   "INSERT INTO main.ignored_markers(frame_id, marker_id, x1, y1, x2, y2, x3, y3, "
                   "x4, y4)"
                   " SELECT m.new_id, i.marker_id, i.x1, i.y1, i.x2, i.y2, i.x3, i.y3, i.x4, i.y4"
                   " FROM part.ignored_markers i JOIN merge_map m ON m.old_id = i.frame_id ORDER "
                   "BY i.id")) &&
               run(QStringLiteral(
                   "INSERT INTO main.review_hints(frame_id, reason, x1, y1, x2, y2, x3, y3, x4, "
                   "y4)"
                   " SELECT m.new_id, h.reason, h.x1, h.y1, h.x2, h.y2, h.x3, h.y3, h.x4, h.y4"
                   " FROM part.review_hints h JOIN merge_map m ON m.old_id = h.frame_id ORDER "
                   "BY h.id")) &&
               run(QStringLiteral("DROP TABLE merge_map"));
    });
}

} // namespace markerlabel
