#include "export/foxgloveexporter.h"

#include "export/datasetexporter.h"
#include "export/mcapwriter.h"
#include "files/contenthash.h"
#include "files/outputfolder.h"
#include "files/regularfile.h"
#include "media/imageheader.h"
#include "media/imageio.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QMap>
#include <QSaveFile>
#include <QSet>

namespace markerlabel {

namespace {
// ---- the JSON Schemas, as Foxglove's message definitions describe the messages ----
QJsonObject object(const QJsonObject &properties, const QStringList &required,
                   const QString &title = {})
{
    QJsonObject o{{"type", "object"}, {"properties", properties}};
    if (!required.isEmpty())
        o.insert(QStringLiteral("required"), QJsonArray::fromStringList(required));
    if (!title.isEmpty())
        o.insert(QStringLiteral("title"), title);
    return o;
}
QJsonObject number()
{
    return {{"type", "number"}};
}
QJsonObject arrayOf(const QJsonObject &items)
{
    return {{"type", "array"}, {"items", items}};
}
QJsonObject timeSchema()
{
    return object(
        {{"sec", QJsonObject{{"type", "integer"}, {"minimum", 0}}},
         {"nsec", QJsonObject{{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}},
        {}, QStringLiteral("time"));
}
QJsonObject colorSchema()
{
    return object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}},
                  {"r", "g", "b", "a"}, QStringLiteral("foxglove.Color"));
}
QJsonObject pointSchema()
{
    return object({{"x", number()}, {"y", number()}}, {"x", "y"},
                  QStringLiteral("foxglove.Point2"));
}
QJsonObject metadataSchema()
{
    return arrayOf(object(
        {{"key", QJsonObject{{"type", "string"}}}, {"value", QJsonObject{{"type", "string"}}}},
        {"key", "value"}, QStringLiteral("foxglove.KeyValuePair")));
}

// ---- colours by status, as the review window draws them (Okabe-Ito) ----
QJsonObject colour(int r, int g, int b, double a = 1.0)
{
    return {{"r", r / 255.0}, {"g", g / 255.0}, {"b", b / 255.0}, {"a", a}};
}
QJsonObject colourOf(const Label &l)
{
    if (l.status == LabelStatus::Rejected)
        return colour(0xd5, 0x5e, 0x00);
    if (l.status == LabelStatus::Suggested)
        return colour(0xf0, 0xe4, 0x42);
    if (l.source == LabelSource::Manual)
        return colour(0x00, 0x72, 0xb2);
    if (l.status == LabelStatus::Accepted)
        return colour(0x00, 0x99, 0x88);
    return colour(0x66, 0xcc, 0xee); // automatic
}

QJsonObject stamp(qint64 ns)
{
    ns = std::max<qint64>(0, ns);
    return {{"sec", QJsonValue(ns / 1'000'000'000)}, {"nsec", QJsonValue(ns % 1'000'000'000)}};
}

// The time Foxglove matches annotations to images by: the image's header stamp, else its record
// time (a stamp of 0 is "not set" in ROS).
qint64 imageTime(const BagOrigin &bag)
{
    return bag.stampNs > 0 ? bag.stampNs : bag.timestampNs;
}

// One bag's frames, by topic.
struct BagFrames {
    QString path;
    QMap<QString, QList<ProjectStore::FrameRecord>> byTopic;
};

// Whether a file there may be replaced: one MarkerLabel wrote (its MCAP header's library).
bool ours(const QString &file)
{
    QFile f;
    QString ignored;
    if (!openRegularFile(file, f, &ignored))
        return false;
    const QByteArray head = f.read(96);
    return head.startsWith("\x89MCAP0\r\n") && head.mid(8).contains(FoxgloveExporter::kLibrary);
}

QString imageFormatOf(const QByteArray &bytes)
{
    const QString format = readImageHeader(bytes).format;
    return format == u"jpeg" ? QStringLiteral("jpeg") : format;
}

// Writes one bag's file; false (and `error`) stops the export.
bool writeBag(const BagFrames &bag, const QString &file, const FoxgloveOptions &options,
              const MarkerSet &markers, const ProjectStore &store, FoxgloveSummary &s,
              QString *error)
{
    QSaveFile out(file); // whole or not at all
    if (!out.open(QIODevice::WriteOnly)) {
        *error = QStringLiteral("cannot write %1: %2").arg(file, out.errorString());
        return false;
    }
    McapWriter mcap(out, QStringLiteral("%1 %2").arg(QLatin1String(FoxgloveExporter::kLibrary),
                                                     QStringLiteral(MARKERLABEL_VERSION)));
    const quint16 annotationsSchema =
        mcap.addSchema(QStringLiteral("foxglove.ImageAnnotations"), QStringLiteral("jsonschema"),
                       FoxgloveExporter::imageAnnotationsSchema());
    const quint16 imageSchema = options.withImages
                                    ? mcap.addSchema(QStringLiteral("foxglove.CompressedImage"),
                                                     QStringLiteral("jsonschema"),
                                                     FoxgloveExporter::compressedImageSchema())
                                    : 0;
    for (auto topic = bag.byTopic.cbegin(); topic != bag.byTopic.cend(); ++topic) {
        const QMap<QString, QString> origin{{"markerlabel.bag", bag.path},
                                            {"markerlabel.image_topic", topic.key()}};
        const quint16 annotations =
            mcap.addChannel(annotationsSchema, topic.key() + QStringLiteral("/annotations"),
                            QStringLiteral("json"), origin);
        // Beside the recording's own topic, not on it: opened with the bag, one topic keeps one
        // schema.
        const quint16 images =
            options.withImages
                ? mcap.addChannel(imageSchema, topic.key() + QStringLiteral("/markerlabel_frames"),
                                  QStringLiteral("json"), origin)
                : 0;
        for (const ProjectStore::FrameRecord &r : topic.value()) {
            const BagOrigin &o = *r.frame.bag;
            const qint64 time = imageTime(o);
            if (options.withImages) {
                QString problem;
                const QString path = store.absolutePath(r.frame.path);
                std::optional<QByteArray> bytes =
                    readRegularFile(path, kMaxImageFileBytes, &problem);
                if (bytes && r.frame.file.known() && contentHash(*bytes) != r.frame.file.hash) {
                    bytes.reset();
                    problem = QStringLiteral("the stored frame changed since it was annotated");
                }
                if (!bytes) {
                    s.problems << QStringLiteral("%1: %2; its image left out").arg(path, problem);
                } else {
                    const QJsonObject image{{"timestamp", stamp(time)},
                                            {"frame_id", o.frameId},
                                            {"format", imageFormatOf(*bytes)},
                                            {"data", QString::fromLatin1(bytes->toBase64())}};
                    mcap.addMessage(images, o.timestampNs, o.timestampNs,
                                    QJsonDocument(image).toJson(QJsonDocument::Compact));
                    ++s.images;
                }
            }
            const QJsonObject message = FoxgloveExporter::annotationsOf(r.frame, r.labels, markers);
            mcap.addMessage(annotations, o.timestampNs, o.timestampNs,
                            QJsonDocument(message).toJson(QJsonDocument::Compact));
            ++s.messages;
            for (const Label &l : r.labels)
                s.labels += l.status == LabelStatus::Rejected ? 0 : 1;
        }
    }
    if (!mcap.finish() || !out.commit()) {
        *error = QStringLiteral("cannot write %1: %2").arg(file, out.errorString());
        return false;
    }
    s.files << file;
    return true;
}
} // namespace

QByteArray FoxgloveExporter::imageAnnotationsSchema()
{
    const QJsonObject circle =
        object({{"timestamp", timeSchema()},
                {"position", pointSchema()},
                {"diameter", number()},
                {"thickness", number()},
                {"fill_color", colorSchema()},
                {"outline_color", colorSchema()},
                {"metadata", metadataSchema()}},
               {"timestamp", "position", "diameter", "thickness", "fill_color", "outline_color"},
               QStringLiteral("foxglove.CircleAnnotation"));
    // 0 unknown, 1 points, 2 line loop (a closed polygon), 3 line strip, 4 line list
    const QJsonObject pointsType{{"type", "integer"}, {"minimum", 0}, {"maximum", 4}};
    const QJsonObject points = object({{"timestamp", timeSchema()},
                                       {"type", pointsType},
                                       {"points", arrayOf(pointSchema())},
                                       {"outline_color", colorSchema()},
                                       {"outline_colors", arrayOf(colorSchema())},
                                       {"fill_color", colorSchema()},
                                       {"thickness", number()},
                                       {"metadata", metadataSchema()}},
                                      {"timestamp", "type", "points", "outline_color",
                                       "outline_colors", "fill_color", "thickness"},
                                      QStringLiteral("foxglove.PointsAnnotation"));
    const QJsonObject text =
        object({{"timestamp", timeSchema()},
                {"position", pointSchema()},
                {"text", QJsonObject{{"type", "string"}}},
                {"font_size", number()},
                {"text_color", colorSchema()},
                {"background_color", colorSchema()},
                {"metadata", metadataSchema()}},
               {"timestamp", "position", "text", "font_size", "text_color", "background_color"},
               QStringLiteral("foxglove.TextAnnotation"));
    QJsonObject schema =
        object({{"timestamp", timeSchema()},
                {"circles", arrayOf(circle)},
                {"points", arrayOf(points)},
                {"texts", arrayOf(text)},
                {"metadata", metadataSchema()}},
               {"circles", "points", "texts"}, QStringLiteral("foxglove.ImageAnnotations"));
    schema.insert(QStringLiteral("description"),
                  QStringLiteral("Marker labels over a camera image, written by MarkerLabel"));
    return QJsonDocument(schema).toJson(QJsonDocument::Compact);
}

QByteArray FoxgloveExporter::compressedImageSchema()
{
    const QJsonObject schema = object(
        {{"timestamp", timeSchema()},
         {"frame_id", QJsonObject{{"type", "string"}}},
         {"data", QJsonObject{{"type", "string"}, {"contentEncoding", "base64"}}},
         {"format", QJsonObject{{"type", "string"}}}},
        {"timestamp", "frame_id", "data", "format"}, QStringLiteral("foxglove.CompressedImage"));
    return QJsonDocument(schema).toJson(QJsonDocument::Compact);
}

QJsonObject FoxgloveExporter::annotationsOf(const Frame &frame, const QList<Label> &labels,
                                            const MarkerSet &markers)
{
    const qint64 time = frame.bag ? imageTime(*frame.bag) : 0;
    QJsonArray polygons, texts;
    for (const Label &l : labels) {
        if (l.status == LabelStatus::Rejected)
            continue;
        // Labels keep OpenCV's pixel centres at integers; Foxglove puts the origin at the top
        // left pixel's top left corner.
        QJsonArray corners;
        for (const QPointF &p : l.corners)
            corners.append(QJsonObject{{"x", p.x() + 0.5}, {"y", p.y() + 0.5}});
        const QJsonObject c = colourOf(l);
        const QJsonArray metadata{
            QJsonObject{{"key", "id"}, {"value", QString::number(l.markerId)}},
            QJsonObject{{"key", "status"}, {"value", keyword(l.status)}},
            QJsonObject{{"key", "source"}, {"value", keyword(l.source)}}};
        polygons.append(QJsonObject{{"timestamp", stamp(time)},
                                    {"type", 2}, // LINE_LOOP: the marker's outline, closed
                                    {"points", corners},
                                    {"outline_color", c},
                                    {"outline_colors", QJsonArray()},
                                    {"fill_color", colour(0, 0, 0, 0)},
                                    {"thickness", 2},
                                    {"metadata", metadata}});
        const std::optional<MarkerClass> cls = markers.classFor(l.markerId);
        const QString name = cls && cls->name != QString::number(l.markerId)
                                 ? QStringLiteral("%1 %2").arg(l.markerId).arg(cls->name)
                                 : QString::number(l.markerId);
        texts.append(QJsonObject{{"timestamp", stamp(time)},
                                 {"position", corners.first()},
                                 {"text", name},
                                 {"font_size", 14},
                                 {"text_color", colour(0, 0, 0)},
                                 {"background_color", c},
                                 {"metadata", metadata}});
    }
    return QJsonObject{{"timestamp", stamp(time)},
                       {"circles", QJsonArray()},
                       {"points", polygons},
                       {"texts", texts}};
}

QString FoxgloveExporter::fileNameFor(const QString &bagPath)
{
    QString name = QFileInfo(bagPath).fileName();
    for (const char *suffix : {".zstd", ".mcap", ".db3", ".bag"})
        if (name.endsWith(QLatin1String(suffix), Qt::CaseInsensitive))
            name.chop(int(qstrlen(suffix)));
    // Two bags of one name in different folders get files of their own.
    const QString hash = QString::fromLatin1(
        QCryptographicHash::hash(bagPath.toUtf8(), QCryptographicHash::Sha1).toHex().left(8));
    return QStringLiteral("%1-%2.markerlabel.mcap")
        .arg(fitToBytes(DatasetExporter::safeStem(name), 120), hash);
}

FoxgloveExporter::Preview FoxgloveExporter::previewOf(const QString &projectFile)
{
    Preview p;
    ProjectStore view;
    if (!view.open(projectFile, ProjectStore::OpenMode::ReadOnly, nullptr))
        return p;
    QSet<QString> bags;
    view.forEachFrame([&](const ProjectStore::FrameRecord &r) {
        const qsizetype labels =
            std::count_if(r.labels.cbegin(), r.labels.cend(),
                          [](const Label &l) { return l.status != LabelStatus::Rejected; });
        if (!r.frame.bag) {
            p.notFromBags += labels > 0 ? 1 : 0;
            return true;
        }
        bags.insert(r.frame.bag->bagPath);
        ++p.frames;
        p.labels += int(labels);
        return true;
    });
    p.bags = int(bags.size());
    return p;
}

bool FoxgloveExporter::exportProject(const ProjectStore &store, const FoxgloveOptions &options,
                                     FoxgloveSummary *summary, QString *error,
                                     const Progress &progress)
{
    FoxgloveSummary local;
    FoxgloveSummary &s = summary ? *summary : local;
    QMap<QString, BagFrames> bags;
    const bool read = store.forEachFrame([&](const ProjectStore::FrameRecord &r) {
        // Every frame of a bag, labelled or not (not yet annotated, unreadable): an empty
        // message clears the previous frame's outlines in Foxglove, where none would leave them
        // drawn. The labels were read from the recorded message, which the bag still holds, so a
        // stored copy of the frame that changed or went does not touch them (only --with-images).
        if (!r.frame.bag)
            return true;
        BagFrames &bag = bags[r.frame.bag->bagPath];
        bag.path = r.frame.bag->bagPath;
        bag.byTopic[r.frame.bag->topic] << r;
        return true;
    });
    if (!read) {
        *error = QStringLiteral("cannot read %1: %2").arg(store.filePath(), store.lastError());
        return false;
    }
    if (bags.isEmpty()) {
        *error = QStringLiteral("nothing to export: no frame of a ROS bag in %1 (frames of "
                                "folders and videos have no recording to go back to)")
                     .arg(store.filePath());
        return false;
    }
    // The folder as the dataset export checks it: made if missing, a link refused, one writer.
    OutputFolder folder;
    if (!folder.open(options.outDir, error))
        return false;
    const MarkerSet markers = store.markerSetOrDefault();
    int done = 0;
    for (const BagFrames &bag : std::as_const(bags)) {
        if (progress && !progress(done, int(bags.size()))) {
            s.cancelled = true;
            break;
        }
        const QString name = fileNameFor(bag.path);
        const EntryStat there = folder.stat(name);
        if (there.exists && (!there.regular || !ours(folder.filePath(name)))) {
            *error = QStringLiteral("%1 is there and MarkerLabel did not write it; remove it or "
                                    "choose another folder")
                         .arg(folder.filePath(name));
            return false;
        }
        if (!writeBag(bag, folder.filePath(name), options, markers, store, s, error))
            return false;
        ++s.bags;
        ++done;
    }
    return true;
}

} // namespace markerlabel
