#include "project/storesql.h"
#include "files/regularfile.h"

#include <QFile>
#include <QVariant>

namespace markerlabel::storesql {

QAtomicInteger<quint64> connectionCounter;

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
    case FrameFilter::ModelSuggestions:
        return QStringLiteral("f.id IN (SELECT frame_id FROM labels WHERE status = 'suggested' AND "
                              "source = 'model')");
    case FrameFilter::HardExamples: // failures and blurred frames, labelled or not
        return QStringLiteral("(") + flagged +
               QStringLiteral(" OR instr(',' || f.flags || ',', ',blurred,') > 0)"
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
    return QStringLiteral(
        "f.id, f.path, f.display_name, f.width, f.height, f.sharpness, f.sequence_id,"
        " f.sequence_index, f.review_state, f.detect_state, f.flags, f.error, f.split, f.bag,"
        " f.bag_topic, f.bag_time_ns, f.bag_stamp_ns, f.bag_frame_id, f.file_size,"
        " f.file_mtime_ns, f.file_hash");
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
    if (!q.value(13).toString().isEmpty())
        f.bag = BagOrigin{q.value(13).toString(), q.value(14).toString(), q.value(15).toLongLong(),
                          q.value(16).toLongLong(), q.value(17).toString()};
    f.file = FileIdentity{q.value(18).toLongLong(), q.value(19).toLongLong(),
                          q.value(20).toString().toLatin1()};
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

QString notNull(const QString &text)
{
    return text.isNull() ? QStringLiteral("") : text;
}

bool labelFitsFrame(const Label &l, int width, int height)
{
    return fitsImage(l.corners, width, height);
}

const QString insertLabelSql = QStringLiteral(
    "INSERT INTO labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
    " box_x, box_y, box_w, box_h, source, status, pass, model, confidence, model_check,"
    " model_sha256) VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)");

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
    q.addBindValue(notNull(l.model));
    q.addBindValue(l.confidence);
    q.addBindValue(keyword(l.check));
    q.addBindValue(notNull(l.modelSha256));
}

bool looksLikeSqlite(const QString &path, QString *error)
{
    QFile file;
    QString problem;
    if (!openRegularFile(path, file, &problem)) {
        *error = QStringLiteral("cannot read project %1: %2").arg(path, problem);
        return false;
    }
    const QByteArray head = file.read(16);
    if (head.isEmpty())
        return true; // an empty file is a project not yet written
    if (head != QByteArray("SQLite format 3\0", 16)) {
        *error =
            QStringLiteral("%1 is not a MarkerLabel project (not an SQLite file); left unchanged")
                .arg(path);
        return false;
    }
    return true;
}

Label labelFromQuery(const QSqlQuery &q)
{
    Label l;
    l.id = q.value(0).toLongLong();
    l.frameId = q.value(1).toLongLong();
    l.markerId = q.value(2).toInt();
    l.classIndex = q.value(3).toInt();
    l.corners = cornersFromQuery(q, 4);
    l.box = QRectF(q.value(12).toDouble(), q.value(13).toDouble(), q.value(14).toDouble(),
                   q.value(15).toDouble());
    l.source = labelSourceFromString(q.value(16).toString()).value_or(LabelSource::Aruco);
    l.status = labelStatusFromString(q.value(17).toString()).value_or(LabelStatus::Auto);
    l.pass = q.value(18).toString();
    l.createdAt = q.value(19).toString();
    l.updatedAt = q.value(20).toString();
    l.model = q.value(21).toString();
    l.confidence = q.value(22).toDouble();
    l.check = modelCheckFromString(q.value(23).toString()).value_or(ModelCheck::None);
    l.modelSha256 = q.value(24).toString();
    return l;
}

const QString labelColumns =
    QStringLiteral("id, frame_id, marker_id, class_index, x1, y1, x2, y2, x3, y3, x4, y4,"
                   " box_x, box_y, box_w, box_h, source, status, pass, created_at, updated_at,"
                   " model, confidence, model_check, model_sha256");

} // namespace markerlabel::storesql
