#include "project/storesql.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// The prediction cache: detections of a model or baseline per frame, keyed by what made them.

namespace markerlabel {

using namespace storesql;

namespace {
// "x1 y1 x2 y2 x3 y3 x4 y4", or empty for none.
QString cornersText(const std::optional<Corners> &corners)
{
    if (!corners)
        return QStringLiteral("");
    QStringList values;
    for (const QPointF &p : *corners)
        values << QString::number(p.x(), 'g', 9) << QString::number(p.y(), 'g', 9);
    return values.join(u' ');
}

std::optional<Corners> cornersFromText(const QString &text)
{
    const QStringList values = text.split(u' ', Qt::SkipEmptyParts);
    if (values.size() != 8)
        return std::nullopt;
    Corners c;
    for (int i = 0; i < 4; ++i)
        c[i] = QPointF(values[2 * i].toDouble(), values[2 * i + 1].toDouble());
    return c;
}
} // namespace

qint64 ProjectStore::predictionSet(const QString &method, const QString &fingerprint)
{
    qint64 id = 0;
    inTransaction([&] {
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.prepare(QStringLiteral(
            "INSERT OR IGNORE INTO prediction_sets(method, fingerprint) VALUES(?, ?)"));
        q.addBindValue(method);
        q.addBindValue(fingerprint);
        if (!q.exec())
            return fail(q.lastError().text());
        q.prepare(
            QStringLiteral("SELECT id FROM prediction_sets WHERE method = ? AND fingerprint = ?"));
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
        mark.prepare(QStringLiteral(
            "INSERT OR IGNORE INTO prediction_frames(set_id, frame_id) VALUES(?, ?)"));
        del.prepare(QStringLiteral("DELETE FROM predictions WHERE set_id = ? AND frame_id = ?"));
        ins.prepare(QStringLiteral("INSERT INTO predictions(set_id, frame_id, marker_id, x, y, w, "
                                   "h, confidence, corners) VALUES(?,?,?,?,?,?,?,?,?)"));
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
                ins.addBindValue(cornersText(d.corners));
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
    q.prepare(QStringLiteral(
        "SELECT frame_id, marker_id, x, y, w, h, confidence, corners FROM predictions WHERE "
        "set_id = ? ORDER BY rowid"));
    q.addBindValue(setId);
    q.exec();
    while (q.next())
        result[q.value(0).toLongLong()].append(
            {q.value(1).toInt(),
             QRectF(q.value(2).toDouble(), q.value(3).toDouble(), q.value(4).toDouble(),
                    q.value(5).toDouble()),
             q.value(6).toDouble(), cornersFromText(q.value(7).toString())});
    return result;
}

} // namespace markerlabel
