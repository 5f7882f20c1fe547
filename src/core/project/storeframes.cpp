#include "project/storesql.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// Frames: adding, reading, detection results, sequences, filters and their counts, review state,
// splits.

namespace markerlabel {

using namespace storesql;

int ProjectStore::addFrames(const QList<NewFrame> &frames, QString *error)
{
    int added = 0;
    const bool ok = inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral(
            "INSERT OR IGNORE INTO frames(path, display_name, group_key, group_order, bag,"
            " bag_topic, bag_time_ns, bag_stamp_ns, bag_frame_id) VALUES(?, ?, ?, ?, ?, ?, ?, ?, "
            "?)"));
        for (const NewFrame &f : frames) {
            q.addBindValue(storedPath(f.absolutePath));
            q.addBindValue(notNull(f.displayName));
            q.addBindValue(notNull(f.groupKey));
            q.addBindValue(f.groupOrder);
            const BagOrigin bag = f.bag.value_or(BagOrigin{});
            q.addBindValue(notNull(bag.bagPath));
            q.addBindValue(notNull(bag.topic));
            q.addBindValue(f.bag ? QVariant(bag.timestampNs) : QVariant());
            q.addBindValue(f.bag ? QVariant(bag.stampNs) : QVariant());
            q.addBindValue(notNull(bag.frameId));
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
    return q.exec(QStringLiteral("SELECT count(*) FROM frames")) && q.next() ? q.value(0).toInt()
                                                                             : 0;
}

std::optional<Frame> ProjectStore::frame(qint64 id) const
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT %1, (SELECT count(*) FROM labels l WHERE l.frame_id = f.id)"
                             " FROM frames f WHERE f.id = ?")
                  .arg(frameColumns()));
    q.addBindValue(id);
    if (!q.exec() || !q.next())
        return std::nullopt;
    Frame f = frameFromQuery(q);
    f.labelCount = q.value(kFrameColumnCount).toInt();
    return f;
}

QList<Frame> ProjectStore::frames() const
{
    QList<Frame> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(
        QStringLiteral("SELECT %1, coalesce(c.n, 0) FROM frames f"
                       " LEFT JOIN (SELECT frame_id, count(*) AS n FROM labels GROUP BY frame_id) c"
                       " ON c.frame_id = f.id ORDER BY f.id")
            .arg(frameColumns()));
    while (q.next()) {
        result.append(frameFromQuery(q));
        result.last().labelCount = q.value(kFrameColumnCount).toInt();
    }
    return result;
}

QList<Frame> ProjectStore::framesToAnnotate(bool includeDone) const
{
    // A frame a person has touched (reviewed, or any label not straight from the detector) is
    // never re-annotated: auto-annotation must not undo human work.
    const QString untouched =
        QStringLiteral("(f.review_state = 'unreviewed' AND NOT EXISTS (SELECT 1 FROM labels l "
                       "WHERE l.frame_id = f.id"
                       " AND NOT (l.source = 'aruco' AND l.status = 'auto')))");
    const QString where = includeDone
                              ? QStringLiteral("f.detect_state <> 'done' OR %1").arg(untouched)
                              : QStringLiteral("f.detect_state <> 'done'");
    QList<Frame> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(QStringLiteral("SELECT %1 FROM frames f WHERE %2 ORDER BY f.id")
               .arg(frameColumns(), where));
    while (q.next())
        result.append(frameFromQuery(q));
    return result;
}

QList<Frame> ProjectStore::framesTouchedByPeople() const
{
    QList<Frame> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    q.exec(
        QStringLiteral("SELECT %1 FROM frames f WHERE f.detect_state = 'done' AND f.file_size >= 0"
                       " AND (f.review_state <> 'unreviewed' OR EXISTS (SELECT 1 FROM labels l"
                       " WHERE l.frame_id = f.id AND NOT (l.source = 'aruco' AND"
                       " l.status = 'auto'))) ORDER BY f.id")
            .arg(frameColumns()));
    while (q.next())
        result.append(frameFromQuery(q));
    return result;
}

namespace {
// The statements that write detections, prepared once per transaction: SQLite compiles each
// prepare, seven per frame before, on the main thread beside the detecting workers.
struct DetectionStatements {
    explicit DetectionStatements(const QSqlDatabase &db)
        : update(db)
        , deleteLabels(db)
        , deleteIgnored(db)
        , deleteHints(db)
        , insertLabel(db)
        , insertIgnored(db)
        , insertHint(db)
        , refresh(db)
        , reopen(db)
    {
        refresh.prepare(QStringLiteral("UPDATE frames SET file_mtime_ns = ? WHERE id = ?"));
        // A person's review was of the old image: the frame goes back to the queue.
        reopen.prepare(
            QStringLiteral("UPDATE frames SET review_state = 'unreviewed' WHERE id = ?"));
        update.prepare(
            QStringLiteral("UPDATE frames SET width = ?, height = ?, sharpness = ?, signature = ?,"
                           " detect_state = ?, flags = ?, error = ?, rejected_candidates = ?,"
                           " file_size = ?, file_mtime_ns = ?, file_hash = ?,"
                           " updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now') WHERE id = ?"));
        // Replace only what the detector itself wrote before; people's labels stay.
        deleteLabels.prepare(QStringLiteral(
            "DELETE FROM labels WHERE frame_id = ? AND source = 'aruco' AND status = 'auto'"));
        deleteIgnored.prepare(QStringLiteral("DELETE FROM ignored_markers WHERE frame_id = ?"));
        deleteHints.prepare(QStringLiteral("DELETE FROM review_hints WHERE frame_id = ?"));
        insertLabel.prepare(insertLabelSql);
        insertIgnored.prepare(QStringLiteral(
            "INSERT INTO ignored_markers(frame_id, marker_id, x1, y1, x2, y2, x3, y3, x4, y4)"
            " VALUES(?,?,?,?,?,?,?,?,?,?)"));
        insertHint.prepare(
            QStringLiteral("INSERT INTO review_hints(frame_id, reason, x1, y1, x2, y2, x3, y3, x4,"
                           " y4) VALUES(?,?,?,?,?,?,?,?,?,?)"));
    }

    // Empty when written, else why not.
    QString write(const FrameDetection &d)
    {
        if (d.recheck == ImageRecheck::Unchanged)
            return {};
        if (d.recheck == ImageRecheck::SameBytes) {
            refresh.addBindValue(d.file.mtimeNs);
            refresh.addBindValue(d.frameId);
            return refresh.exec() ? QString() : refresh.lastError().text();
        }
        update.addBindValue(d.width);
        update.addBindValue(d.height);
        update.addBindValue(d.sharpness);
        update.addBindValue(d.signature);
        update.addBindValue(keyword(d.ok ? DetectState::Done : DetectState::Failed));
        update.addBindValue(notNull(d.flags.join(u',')));
        update.addBindValue(notNull(d.error));
        update.addBindValue(d.rejectedCandidates);
        update.addBindValue(d.file.size);
        update.addBindValue(d.file.mtimeNs);
        update.addBindValue(notNull(QString::fromLatin1(d.file.hash)));
        update.addBindValue(d.frameId);
        if (!update.exec())
            return update.lastError().text();
        if (update.numRowsAffected() != 1)
            return QStringLiteral("frame %1 is not in the project").arg(d.frameId);
        if (d.recheck == ImageRecheck::Changed) {
            reopen.addBindValue(d.frameId);
            if (!reopen.exec())
                return reopen.lastError().text();
        }
        for (QSqlQuery *del : {&deleteLabels, &deleteIgnored, &deleteHints}) {
            del->addBindValue(d.frameId);
            if (!del->exec())
                return del->lastError().text();
        }
        for (const Label &l : d.labels) {
            bindLabel(insertLabel, d.frameId, l);
            if (!insertLabel.exec())
                return insertLabel.lastError().text();
        }
        for (const IgnoredMarker &m : d.ignored) {
            insertIgnored.addBindValue(d.frameId);
            insertIgnored.addBindValue(m.markerId);
            bindCorners(insertIgnored, m.corners);
            if (!insertIgnored.exec())
                return insertIgnored.lastError().text();
        }
        for (const ReviewHint &h : d.hints) {
            insertHint.addBindValue(d.frameId);
            insertHint.addBindValue(h.reason);
            bindCorners(insertHint, h.corners);
            if (!insertHint.exec())
                return insertHint.lastError().text();
        }
        return {};
    }

    QSqlQuery update, deleteLabels, deleteIgnored, deleteHints, insertLabel, insertIgnored,
        insertHint, refresh, reopen;
};
} // namespace

bool ProjectStore::writeDetections(const QList<FrameDetection> &detections)
{
    DetectionStatements statements(QSqlDatabase::database(m_connectionName, false));
    for (const FrameDetection &d : detections) {
        const QString error = statements.write(d);
        if (!error.isEmpty())
            return fail(error);
    }
    return true;
}

bool ProjectStore::saveDetection(const FrameDetection &detection)
{
    return inTransaction([&] { return writeDetections({detection}); });
}

bool ProjectStore::saveDetections(const QList<FrameDetection> &detections)
{
    return inTransaction([&] { return writeDetections(detections); });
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
        q.prepare(
            QStringLiteral("UPDATE frames SET sequence_id = ?, sequence_index = ? WHERE id = ?"));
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
    q.exec(QStringLiteral("SELECT f.id FROM frames f WHERE %1 ORDER BY %2")
               .arg(filterCondition(filter), sortClause(sort)));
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
    q.exec(QStringLiteral("SELECT %1, (SELECT count(*) FROM labels l WHERE l.frame_id = f.id AND "
                          "l.status <> 'rejected')"
                          " FROM frames f WHERE f.id IN (%2)")
               .arg(frameColumns(), idTexts.join(u',')));
    while (q.next()) {
        Frame f = frameFromQuery(q);
        f.labelCount = q.value(kFrameColumnCount).toInt();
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
        sums << QStringLiteral("coalesce(sum((%1) AND f.review_state <> 'unreviewed'), 0)")
                    .arg(filterCondition(FrameFilter(i)));
    QList<int> counts(2 * kFrameFilterCount, 0);
    QSqlQuery q(db);
    if (q.exec(QStringLiteral("SELECT %1 FROM frames f").arg(sums.join(u','))) && q.next())
        for (int i = 0; i < counts.size(); ++i)
            counts[i] = q.value(i).toInt();
    return counts;
}
} // namespace

QList<int> ProjectStore::filterCounts() const
{
    return countFilters(QSqlDatabase::database(m_connectionName, false));
}

QList<int> ProjectStore::filterCountsOf(const QString &file)
{
    const QString name =
        QStringLiteral("markerlabel-counts-%1").arg(connectionCounter.fetchAndAddRelaxed(1));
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

bool ProjectStore::setReviewState(qint64 frameId, ReviewState state)
{
    return inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral(
            "UPDATE frames SET review_state = ?, updated_at = strftime('%Y-%m-%dT%H:%M:%fZ','now')"
            " WHERE id = ?"));
        q.addBindValue(keyword(state));
        q.addBindValue(frameId);
        if (!q.exec())
            return fail(q.lastError().text());
        return q.numRowsAffected() == 1 ||
               fail(QStringLiteral("frame %1 is not in the project").arg(frameId));
    });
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
                                    const QString &split, const QList<Label> &labels,
                                    qint64 *frameId, const FileIdentity &file)
{
    return inTransaction([&] {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QSqlQuery q(db);
        q.prepare(QStringLiteral(
            "INSERT INTO frames(path, display_name, group_key, group_order, width, height,"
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
        d.file = file;
        return writeDetections({d}); // the same label rows auto-annotation writes
    });
}

} // namespace markerlabel
