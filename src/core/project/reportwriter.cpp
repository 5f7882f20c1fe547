#include "project/reportwriter.h"

#include "detection/framedetector.h"
#include "files/contenthash.h"
#include "files/regularfile.h"

#include <QFileInfo>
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

QJsonObject labelJson(const Label &l, const MarkerSet &markers)
{
    const std::optional<MarkerClass> cls = markers.classFor(l.markerId);
    QJsonObject label{{"id", l.markerId},
                      {"class", l.classIndex},
                      {"name", cls ? cls->name : QString::number(l.markerId)},
                      {"corners", cornersJson(l.corners)},
                      {"box", QJsonArray{l.box.x(), l.box.y(), l.box.width(), l.box.height()}},
                      {"source", keyword(l.source)},
                      {"status", keyword(l.status)},
                      {"pass", l.pass}};
    if (l.source == LabelSource::Model) {
        label.insert(QStringLiteral("confidence"), l.confidence);
        label.insert(QStringLiteral("check"), keyword(l.check));
        label.insert(QStringLiteral("model"),
                     QJsonObject{{"name", l.model}, {"sha256", l.modelSha256}});
    }
    return label;
}

// The frame's image as stored, relative to the report's root; its human name beside it where the
// two differ (a bag frame's "bag/topic @ 1.234 s").
void addFile(QJsonObject &entry, const Frame &f)
{
    entry.insert(QStringLiteral("file"), f.path);
    if (f.displayName != f.path)
        entry.insert(QStringLiteral("display"), f.displayName);
}

QJsonObject imageJson(const ProjectStore::FrameRecord &r, const MarkerSet &markers)
{
    const Frame &f = r.frame;
    QJsonArray labels, ignored, hints;
    for (const Label &l : r.labels)
        labels.append(labelJson(l, markers));
    for (const IgnoredMarker &m : r.ignored)
        ignored.append(QJsonObject{{"id", m.markerId}, {"corners", cornersJson(m.corners)}});
    for (const ReviewHint &h : r.hints) // where a flag's evidence lies
        hints.append(QJsonObject{{"reason", h.reason}, {"corners", cornersJson(h.corners)}});
    QJsonObject image{{"width", f.width},
                      {"height", f.height},
                      {"flags", QJsonArray::fromStringList(f.flags)},
                      {"sharpness", f.sharpness},
                      {"review", keyword(f.reviewState)},
                      {"labels", labels}};
    addFile(image, f);
    if (!ignored.isEmpty())
        image.insert(QStringLiteral("ignored"), ignored);
    if (!hints.isEmpty())
        image.insert(QStringLiteral("hints"), hints);
    if (f.bag)
        image.insert(QStringLiteral("bag"), bagJson(*f.bag));
    if (f.sequenceId > 0)
        image.insert(QStringLiteral("sequence"),
                     QJsonObject{{"id", f.sequenceId}, {"index", f.sequenceIndex}});
    if (!f.split.isEmpty())
        image.insert(QStringLiteral("split"), f.split);
    return image;
}

// The counts the summary gives, gathered frame by frame.
struct Tally {
    QMap<int, int> perId;
    QMap<QString, int> perFlag;
    int annotated = 0, labels = 0, ignored = 0, needsReview = 0, pending = 0, failed = 0,
        missing = 0, changed = 0;

    void add(const ProjectStore::FrameRecord &r)
    {
        const Frame &f = r.frame;
        annotated += 1;
        labels += int(r.labels.size());
        ignored += int(r.ignored.size());
        for (const Label &l : r.labels)
            ++perId[l.markerId];
        // The review queue, as the window counts it; flags stay as history.
        if (f.flags.contains(QLatin1String(flag::NeedsReview)) &&
            f.reviewState == ReviewState::Unreviewed)
            ++needsReview;
        for (const QString &fl : f.flags)
            ++perFlag[fl];
    }
    QJsonObject summary(const ProjectStore &store, int importProblems) const
    {
        QJsonObject byId, byFlag;
        for (auto it = perId.cbegin(); it != perId.cend(); ++it)
            byId.insert(QString::number(it.key()), it.value());
        for (auto it = perFlag.cbegin(); it != perFlag.cend(); ++it)
            byFlag.insert(it.key(), it.value());
        return QJsonObject{{"frames", store.counts().frames},
                           {"annotated", annotated},
                           {"failed", failed + importProblems},
                           {"pending", pending},
                           {"missing", missing},
                           {"changed", changed},
                           {"labels", labels},
                           {"ignored_markers", ignored},
                           {"needs_review", needsReview},
                           {"sequences", store.counts().sequences},
                           {"labels_by_id", byId},
                           {"flags", byFlag}};
    }
};

// Why an image that is there is not the one its labels were read from: its size or time differ
// from the annotation's and so does its content (one stat per frame; the content is read only
// then, so that a report of a million frames reads no image it need not). Empty if it is.
QString imageChange(const Frame &frame, const QString &path)
{
    const std::optional<FileIdentity> now = statIdentity(path);
    if (!now || !frame.file.known() ||
        (now->size == frame.file.size && now->mtimeNs == frame.file.mtimeNs))
        return {};
    QString ignored;
    const std::optional<QByteArray> hash = fileContentHash(path, &ignored);
    return hash && *hash == frame.file.hash
               ? QString()
               : QStringLiteral("image changed since it was annotated");
}

// What a report says before its frames: what it is, the project, where its files lie.
QJsonObject header(const ProjectStore &store)
{
    QJsonObject head{{"report", "markerlabel"},
                     {"version", ReportWriter::kVersion},
                     {"project", store.filePath()},
                     {"root", store.projectDir().absolutePath()}};
    const std::optional<QJsonObject> detector = store.detectorRecord();
    head.insert(QStringLiteral("detector"), detector ? QJsonValue(*detector) : QJsonValue());
    return head;
}

// Walks the project: each frame as an image (annotated), an error (failed) or nothing (pending).
bool walk(const ProjectStore &store, Tally &tally,
          const std::function<void(const QString &kind, const QJsonObject &)> &emitEntry)
{
    const MarkerSet markers = store.markerSet().value_or(MarkerSet());
    return store.forEachFrame([&](const ProjectStore::FrameRecord &r) {
        if (r.frame.detectState == DetectState::Pending) {
            ++tally.pending;
        } else if (r.frame.detectState == DetectState::Failed) {
            ++tally.failed;
            QJsonObject error{{"kind", "unreadable"}, {"error", r.frame.error}};
            addFile(error, r.frame);
            emitEntry(QStringLiteral("error"), error);
        } else if (const QString why = imageChange(r.frame, store.absolutePath(r.frame.path));
                   !why.isEmpty()) {
            ++tally.changed;
            QJsonObject error{{"kind", "changed"},
                              {"error", QStringLiteral("%1; its %2 labels are not reported")
                                            .arg(why)
                                            .arg(r.labels.size())}};
            addFile(error, r.frame);
            emitEntry(QStringLiteral("error"), error);
        } else if (!QFileInfo::exists(store.absolutePath(r.frame.path))) {
            // Every image listed opens; one whose file is gone is said, not listed.
            ++tally.missing;
            QJsonObject error{
                {"kind", "missing"},
                {"error",
                 QStringLiteral("image file is gone (moved or deleted since it was annotated); "
                                "its %1 labels are not reported")
                     .arg(r.labels.size())}};
            addFile(error, r.frame);
            emitEntry(QStringLiteral("error"), error);
        } else {
            tally.add(r);
            emitEntry(QStringLiteral("image"), imageJson(r, markers));
        }
        return true;
    });
}

QJsonObject problemJson(const ReportProblem &p)
{
    return QJsonObject{{"file", p.file}, {"kind", "input"}, {"error", p.message}};
}
} // namespace

QJsonObject ReportWriter::build(const ProjectStore &store,
                                const QList<ReportProblem> &importProblems)
{
    QJsonArray images, errors;
    for (const ReportProblem &p : importProblems)
        errors.append(problemJson(p));
    Tally tally;
    walk(store, tally, [&](const QString &kind, const QJsonObject &entry) {
        (kind == u"image" ? images : errors).append(entry);
    });
    QJsonObject report = header(store);
    report.insert(QStringLiteral("images"), images);
    report.insert(QStringLiteral("errors"), errors);
    report.insert(QStringLiteral("summary"), tally.summary(store, int(importProblems.size())));
    return report;
}

bool ReportWriter::write(const QJsonObject &report, const QString &path, QString *error)
{
    return writeFileWhole(path, QJsonDocument(report).toJson(QJsonDocument::Indented), error);
}

bool ReportWriter::writeLines(const ProjectStore &store, const QList<ReportProblem> &importProblems,
                              const QString &path, QString *error)
{
    // Written to a temporary beside the report and renamed into place: whole or not at all.
    QSaveFile out(path);
    if (!out.open(QIODevice::WriteOnly)) {
        *error = QStringLiteral("cannot write report %1: %2").arg(path, out.errorString());
        return false;
    }
    auto line = [&](const QJsonObject &o) {
        out.write(QJsonDocument(o).toJson(QJsonDocument::Compact));
        out.write("\n", 1);
    };
    line(header(store));
    for (const ReportProblem &p : importProblems)
        line(QJsonObject{{"error", problemJson(p)}});
    Tally tally;
    const bool read = walk(store, tally, [&](const QString &kind, const QJsonObject &entry) {
        line(QJsonObject{{kind, entry}});
    });
    line(QJsonObject{{"summary", tally.summary(store, int(importProblems.size()))}});
    if (!read || !out.commit()) {
        *error = QStringLiteral("cannot write report %1: %2")
                     .arg(path, read ? out.errorString() : store.lastError());
        out.cancelWriting();
        return false;
    }
    return true;
}

} // namespace markerlabel
