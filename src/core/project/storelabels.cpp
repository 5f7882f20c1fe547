#include "project/storesql.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

#include <algorithm>

// Labels: one at a time for review edits, suggestions replaced in bulk, reading per frame.

namespace markerlabel {

using namespace storesql;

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
            " box_x, box_y, box_w, box_h, source, status, pass, model, confidence, model_check,"
            " model_sha256, id, created_at) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,"
            " coalesce(?, strftime('%Y-%m-%dT%H:%M:%fZ','now')))"));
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
        q.prepare(
            QStringLiteral("UPDATE labels SET marker_id = ?, class_index = ?, x1 = ?, y1 = ?, x2 = "
                           "?, y2 = ?, x3 = ?, y3 = ?,"
                           " x4 = ?, y4 = ?, box_x = ?, box_y = ?, box_w = ?, box_h = ?, source = "
                           "?, status = ?, pass = ?,"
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
        return q.numRowsAffected() == 1 ||
               fail(QStringLiteral("label %1 is not in the project").arg(label.id));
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
        return q.numRowsAffected() == 1 ||
               fail(QStringLiteral("label %1 is not in the project").arg(id));
    });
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
        QHash<qint64, QSize> sizes;
        for (const Label &l : fresh) {
            auto size = sizes.find(l.frameId);
            if (size == sizes.end()) {
                const std::optional<Frame> f = frame(l.frameId);
                size = sizes.insert(l.frameId, f ? QSize(f->width, f->height) : QSize());
            }
            if (!labelFitsFrame(l, size->width(), size->height()))
                continue;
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

bool ProjectStore::saveProposals(const QList<FrameProposals> &batch)
{
    return inTransaction([&] {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QSqlQuery del(db), ins(db), flags(db);
        del.prepare(QStringLiteral("DELETE FROM labels WHERE id = ? AND source = 'model' AND "
                                   "status = 'suggested'"));
        ins.prepare(insertLabelSql);
        flags.prepare(QStringLiteral("UPDATE frames SET flags = ? WHERE id = ?"));
        for (const FrameProposals &p : batch) {
            for (qint64 id : p.stale) {
                del.addBindValue(id);
                if (!del.exec())
                    return fail(del.lastError().text());
            }
            const std::optional<Frame> f = frame(p.frameId);
            if (!f)
                continue;
            for (const Label &l : p.suggestions) {
                if (!labelFitsFrame(l, f->width, f->height))
                    continue;
                bindLabel(ins, p.frameId, l);
                if (!ins.exec())
                    return fail(ins.lastError().text());
            }
            QStringList all = f->flags;
            all.removeAll(QLatin1String(flag::ModelSeesMarker));
            all.removeAll(QLatin1String(flag::ModelDisagrees));
            all.removeAll(QLatin1String(flag::NeedsReview));
            all << p.flags;
            // Blurred is information, not a reason: needs_review stays while a reason does.
            const bool reason = std::any_of(all.cbegin(), all.cend(), [](const QString &fl) {
                return fl != QLatin1String(flag::Blurred);
            });
            if (reason)
                all.prepend(QLatin1String(flag::NeedsReview));
            flags.addBindValue(notNull(all.join(u',')));
            flags.addBindValue(p.frameId);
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
    q.prepare(
        QStringLiteral("SELECT %1 FROM labels WHERE frame_id = ? ORDER BY id").arg(labelColumns));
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

QList<ReviewHint> ProjectStore::reviewHints(qint64 frameId) const
{
    QList<ReviewHint> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("SELECT reason, x1, y1, x2, y2, x3, y3, x4, y4 FROM review_hints"
                             " WHERE frame_id = ? ORDER BY id"));
    q.addBindValue(frameId);
    q.exec();
    while (q.next())
        result.append({q.value(0).toString(), cornersFromQuery(q, 1)});
    return result;
}

} // namespace markerlabel
