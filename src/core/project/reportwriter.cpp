#include "project/reportwriter.h"

#include "detection/framedetector.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QMap>
#include <QSaveFile>

namespace markerlabel {

namespace {
QJsonArray cornersJson(const Corners &corners)
{
    QJsonArray array;
    for (const QPointF &p : corners)
        array.append(QJsonArray{p.x(), p.y()});
    return array;
}

// Record time and header stamp as exact 64-bit integers.
QJsonObject bagJson(const BagOrigin &bag)
{
    return QJsonObject{{"path", bag.bagPath},
                       {"topic", bag.topic},
                       {"timestamp_ns", QJsonValue(bag.timestampNs)},
                       {"stamp_ns", QJsonValue(bag.stampNs)},
                       {"frame_id", bag.frameId}};
}
} // namespace

QJsonObject ReportWriter::build(const ProjectStore &store,
                                const QList<ReportProblem> &importProblems)
{
    const MarkerSet markers = store.markerSet().value_or(MarkerSet());
    QJsonArray images, errors;
    QMap<int, int> perId;
    int labelCount = 0, ignoredCount = 0, needsReview = 0, pending = 0;
    QMap<QString, int> perFlag;
    for (const ReportProblem &p : importProblems)
        errors.append(QJsonObject{{"file", p.file}, {"error", p.message}});
    for (const Frame &f : store.frames()) {
        if (f.detectState == DetectState::Failed) {
            errors.append(QJsonObject{{"file", f.displayName}, {"error", f.error}});
            continue;
        }
        if (f.detectState == DetectState::Pending) {
            ++pending;
            continue;
        }
        QJsonArray labels;
        for (const Label &l : store.labels(f.id)) {
            const std::optional<MarkerClass> cls = markers.classFor(l.markerId);
            labels.append(QJsonObject{
                {"id", l.markerId},
                {"class", l.classIndex},
                {"name", cls ? cls->name : QString::number(l.markerId)},
                {"corners", cornersJson(l.corners)},
                {"box", QJsonArray{l.box.x(), l.box.y(), l.box.width(), l.box.height()}},
                {"source", keyword(l.source)},
                {"status", keyword(l.status)},
                {"pass", l.pass}});
            ++perId[l.markerId];
            ++labelCount;
        }
        QJsonArray ignored;
        for (const IgnoredMarker &m : store.ignoredMarkers(f.id)) {
            ignored.append(QJsonObject{{"id", m.markerId}, {"corners", cornersJson(m.corners)}});
            ++ignoredCount;
        }
        QJsonObject image{
            {"file", f.displayName},    {"width", f.width},
            {"height", f.height},       {"flags", QJsonArray::fromStringList(f.flags)},
            {"sharpness", f.sharpness}, {"review", keyword(f.reviewState)},
            {"labels", labels}};
        if (!ignored.isEmpty())
            image.insert(QStringLiteral("ignored"), ignored);
        QJsonArray hints; // where a flag's evidence lies
        for (const ReviewHint &h : store.reviewHints(f.id))
            hints.append(QJsonObject{{"reason", h.reason}, {"corners", cornersJson(h.corners)}});
        if (!hints.isEmpty())
            image.insert(QStringLiteral("hints"), hints);
        if (f.bag)
            image.insert(QStringLiteral("bag"), bagJson(*f.bag));
        if (f.sequenceId > 0)
            image.insert(QStringLiteral("sequence"),
                         QJsonObject{{"id", f.sequenceId}, {"index", f.sequenceIndex}});
        if (f.flags.contains(QLatin1String(flag::NeedsReview)) &&
            f.reviewState == ReviewState::Unreviewed)
            ++needsReview; // the review queue, as the window counts it; flags stay as history
        for (const QString &fl : f.flags)
            ++perFlag[fl];
        images.append(image);
    }
    QJsonObject byId, byFlag;
    for (auto it = perId.cbegin(); it != perId.cend(); ++it)
        byId.insert(QString::number(it.key()), it.value());
    for (auto it = perFlag.cbegin(); it != perFlag.cend(); ++it)
        byFlag.insert(it.key(), it.value());
    const ProjectCounts counts = store.counts();
    QJsonObject summary{{"frames", counts.frames},
                        {"annotated", images.size()},
                        {"failed", counts.failed + int(importProblems.size())},
                        {"pending", pending},
                        {"labels", labelCount},
                        {"ignored_markers", ignoredCount},
                        {"needs_review", needsReview},
                        {"sequences", counts.sequences},
                        {"labels_by_id", byId},
                        {"flags", byFlag}};
    QJsonObject report{{"images", images}, {"errors", errors}, {"summary", summary}};
    if (const std::optional<QJsonObject> detector = store.detectorRecord())
        report.insert(QStringLiteral("detector"), *detector);
    return report;
}

bool ReportWriter::write(const QJsonObject &report, const QString &path, QString *error)
{
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) {
        if (error)
            *error = QStringLiteral("cannot write report %1: %2").arg(path, file.errorString());
        return false;
    }
    file.write(QJsonDocument(report).toJson(QJsonDocument::Indented));
    if (!file.commit()) {
        if (error)
            *error = QStringLiteral("cannot write report %1: %2").arg(path, file.errorString());
        return false;
    }
    return true;
}

} // namespace markerlabel
