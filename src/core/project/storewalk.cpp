#include "project/storesql.h"

#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// Every frame with its labels, ignored markers and hints, in one pass: four ordered queries read
// side by side, so a million frames cost four statements and flat memory (the report's stream).

namespace markerlabel {

using namespace storesql;

namespace {
// A forward-only query over rows ordered by frame id; hands out each frame's rows in turn.
template<typename Row> class RowsByFrame
{
public:
    RowsByFrame(const QSqlDatabase &db, const QString &sql, int frameColumn,
                std::function<Row(const QSqlQuery &)> read)
        : m_query(db)
        , m_frameColumn(frameColumn)
        , m_read(std::move(read))
    {
        m_query.setForwardOnly(true);
        m_query.exec(sql);
        m_more = m_query.next();
    }
    QList<Row> of(qint64 frameId)
    {
        QList<Row> rows;
        while (m_more && m_query.value(m_frameColumn).toLongLong() < frameId)
            m_more = m_query.next(); // rows of frames not in this walk: none, but be safe
        while (m_more && m_query.value(m_frameColumn).toLongLong() == frameId) {
            rows.append(m_read(m_query));
            m_more = m_query.next();
        }
        return rows;
    }

private:
    QSqlQuery m_query;
    int m_frameColumn;
    std::function<Row(const QSqlQuery &)> m_read;
    bool m_more = false;
};
} // namespace

bool ProjectStore::forEachFrame(const std::function<bool(const FrameRecord &)> &visit) const
{
    const QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
    RowsByFrame<Label> labels(
        db, QStringLiteral("SELECT %1 FROM labels ORDER BY frame_id, id").arg(labelColumns), 1,
        [](const QSqlQuery &q) { return labelFromQuery(q); });
    RowsByFrame<IgnoredMarker> ignored(
        db,
        QStringLiteral("SELECT frame_id, marker_id, x1, y1, x2, y2, x3, y3, x4, y4 FROM "
                       "ignored_markers ORDER BY frame_id, id"),
        0, [](const QSqlQuery &q) {
            return IgnoredMarker{q.value(1).toInt(), cornersFromQuery(q, 2)};
        });
    RowsByFrame<ReviewHint> hints(
        db,
        QStringLiteral("SELECT frame_id, reason, x1, y1, x2, y2, x3, y3, x4, y4 FROM "
                       "review_hints ORDER BY frame_id, id"),
        0, [](const QSqlQuery &q) {
            return ReviewHint{q.value(1).toString(), cornersFromQuery(q, 2)};
        });
    QSqlQuery frames(db);
    frames.setForwardOnly(true);
    if (!frames.exec(QStringLiteral("SELECT %1 FROM frames f ORDER BY f.id").arg(frameColumns())))
        return fail(frames.lastError().text());
    while (frames.next()) {
        FrameRecord record;
        record.frame = frameFromQuery(frames);
        record.labels = labels.of(record.frame.id);
        record.frame.labelCount = int(record.labels.size());
        record.ignored = ignored.of(record.frame.id);
        record.hints = hints.of(record.frame.id);
        if (!visit(record))
            return true;
    }
    return true;
}

} // namespace markerlabel
