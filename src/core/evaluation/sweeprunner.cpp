#include "evaluation/sweeprunner.h"

#include "detection/framedetector.h"
#include "evaluation/onnxdetector.h"
#include "evaluation/predictionreader.h"
#include "export/datasetexporter.h"
#include "export/yoloformat.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

namespace markerlabel {

namespace {
QString fingerprintOfFile(const QString &path)
{
    const QFileInfo info(path);
    return QStringLiteral("%1|%2|%3").arg(info.absoluteFilePath()).arg(info.size()).arg(info.lastModified().toMSecsSinceEpoch());
}

QString fingerprintOfFolder(const QString &dir)
{
    QCryptographicHash hash(QCryptographicHash::Sha1);
    QStringList entries;
    QDirIterator it(dir, {QStringLiteral("*.txt")}, QDir::Files);
    while (it.hasNext()) {
        const QFileInfo f(it.next());
        entries << QStringLiteral("%1|%2|%3").arg(f.fileName()).arg(f.size()).arg(f.lastModified().toMSecsSinceEpoch());
    }
    entries.sort();
    hash.addData(entries.join(u'\n').toUtf8());
    return QFileInfo(dir).absoluteFilePath() + u'|' + QString::fromLatin1(hash.result().toHex());
}

// Model class index -> marker ID, from class names (an integer name is the ID, otherwise a
// class name of the project); without names, the project's own class indices.
QHash<int, int> classMap(const QMap<int, QString> &names, const MarkerSet &markers, QString *error)
{
    QHash<int, int> map;
    if (names.isEmpty()) {
        for (const MarkerClass &c : markers.classes())
            map.insert(c.classIndex, c.markerId);
        return map;
    }
    for (auto it = names.cbegin(); it != names.cend(); ++it) {
        bool isNumber = false;
        const int id = it.value().toInt(&isNumber);
        const std::optional<MarkerClass> cls = isNumber ? markers.classFor(id) : markers.classForName(it.value());
        if (!cls) {
            *error = QStringLiteral("class %1 '%2' is not a marker of this project").arg(it.key()).arg(it.value());
            return {};
        }
        map.insert(it.key(), cls->markerId);
    }
    return map;
}
} // namespace

bool SweepRunner::run(ProjectStore *store, const SweepRequest &request, SweepResult *result, QStringList *problems,
                      QString *error, const Progress &progress)
{
    auto fail = [&](const QString &message) {
        if (error)
            *error = message;
        return false;
    };
    if (request.model.isEmpty() == request.predictionsDir.isEmpty())
        return fail(QStringLiteral("give either a model or a predictions folder"));
    const MarkerSet markers = store->markerSet().value_or(*MarkerSet::preset(QStringLiteral("rcll")));

    // The frames and their ground truth.
    QSet<QString> exportTest;
    QMap<int, QString> exportNames;
    if (request.frames == SweepFrames::Export) {
        QFile manifest(QDir(request.exportDir).filePath(QString::fromLatin1(DatasetExporter::kManifest)));
        if (!manifest.open(QIODevice::ReadOnly))
            return fail(QStringLiteral("%1 is not a MarkerLabel export (no %2)").arg(request.exportDir, manifest.fileName()));
        for (const QJsonValue &v : QJsonDocument::fromJson(manifest.readAll()).object().value(QLatin1String("images")).toArray())
            if (v.toObject().value(QLatin1String("split")).toString() == QLatin1String("test")
                && !v.toObject().contains(QLatin1String("augmentation")))
                exportTest.insert(v.toObject().value(QLatin1String("frame")).toString());
        QFile yaml(QDir(request.exportDir).filePath(QStringLiteral("data.yaml")));
        if (yaml.open(QIODevice::ReadOnly))
            if (auto parsed = YoloFormatIo::readDataYaml(QString::fromUtf8(yaml.readAll()), nullptr))
                exportNames = parsed->names;
    }
    const QHash<qint64, QList<Label>> allLabels = store->labelsByFrame();
    QList<SweepFrame> frames;
    QList<PredictionFrame> predictionFrames;
    QHash<qint64, QString> paths;
    for (const Frame &f : store->frames()) {
        const bool reviewed = f.reviewState == ReviewState::Reviewed || f.reviewState == ReviewState::Negative;
        const bool wanted = request.frames == SweepFrames::Reviewed ? reviewed
                            : request.frames == SweepFrames::Test   ? reviewed && f.split == QLatin1String("test")
                                                                    : exportTest.contains(f.displayName);
        if (!wanted)
            continue;
        SweepFrame frame{f.id, f.displayName, f.sharpness, {}};
        for (const Label &l : allLabels.value(f.id))
            if (l.status == LabelStatus::Accepted)
                frame.truth.append({l.markerId, boundingBox(l.corners)});
        frames << frame;
        predictionFrames.append({f.id, f.displayName, QSize(f.width, f.height)});
        paths.insert(f.id, store->absolutePath(f.path));
    }
    if (frames.isEmpty())
        return fail(request.frames == SweepFrames::Test
                        ? QStringLiteral("no reviewed frames in a test split: export the project first, or use --frames reviewed")
                        : QStringLiteral("no frames with reviewed ground truth to evaluate on"));
    const double floor = request.options.thresholds.isEmpty()
                             ? 0.25
                             : *std::min_element(request.options.thresholds.cbegin(), request.options.thresholds.cend());

    // The model's detections, from the cache where it has them.
    QHash<qint64, QList<Detection>> model;
    QString message;
    if (!request.model.isEmpty()) {
        std::unique_ptr<OnnxDetector> detector = OnnxDetector::load(request.model, &message);
        if (!detector)
            return fail(message);
        const QHash<int, int> classes = classMap(detector->names().isEmpty() ? exportNames : detector->names(), markers, &message);
        if (classes.isEmpty())
            return fail(QStringLiteral("%1: %2").arg(request.model, message));
        const qint64 set = store->predictionSet(QStringLiteral("model"),
                                                fingerprintOfFile(request.model) + QStringLiteral("|floor=%1").arg(floor));
        const QSet<qint64> cached = store->framesWithPredictions(set);
        QHash<qint64, QList<Detection>> batch;
        int done = 0;
        for (const SweepFrame &f : frames) {
            ++done;
            if (cached.contains(f.frameId))
                continue;
            QString frameError;
            QList<Detection> list;
            for (const ModelDetection &d : detector->detect(paths.value(f.frameId), floor, request.nmsIou, &frameError)) {
                if (!classes.contains(d.classIndex)) {
                    frameError = QStringLiteral("%1: the model output class %2, which has no name").arg(request.model).arg(d.classIndex);
                    break;
                }
                list.append({classes.value(d.classIndex), d.box, d.confidence});
            }
            if (!frameError.isEmpty()) {
                if (frameError.startsWith(request.model))
                    return fail(frameError); // the model itself is unusable
                if (problems)
                    *problems << frameError;
                continue;
            }
            batch.insert(f.frameId, list);
            if (batch.size() >= 16 || done == frames.size()) {
                if (!store->savePredictions(set, batch))
                    return fail(store->lastError());
                batch.clear();
            }
            if (progress && !progress(QStringLiteral("inference"), done, int(frames.size())))
                return fail(QStringLiteral("cancelled; the detections so far are cached"));
        }
        if (!batch.isEmpty() && !store->savePredictions(set, batch))
            return fail(store->lastError());
        model = store->predictions(set);
    } else {
        const QString yamlDir = request.exportDir.isEmpty() ? QString() : request.exportDir;
        const QHash<int, int> classes = classMap(exportNames, markers, &message);
        if (classes.isEmpty())
            return fail(message);
        const PredictionReadResult read = PredictionReader::read(request.predictionsDir, predictionFrames, classes);
        if (!read.error.isEmpty())
            return fail(read.error);
        if (problems)
            *problems << read.problems;
        const qint64 set = store->predictionSet(QStringLiteral("predictions"), fingerprintOfFolder(request.predictionsDir));
        store->savePredictions(set, read.detections);
        model = read.detections;
    }

    // Plain OpenCV with every ID of the dictionary (a misread ID counts against it, as in the
    // paper), and MarkerLabel's robust passes with the project's whitelist (automatic labels only).
    QHash<QString, QHash<qint64, QList<Detection>>> baselines;
    for (const QString &method : {QStringLiteral("opencv_default"), QStringLiteral("opencv_robust")}) {
        const bool robust = method == QLatin1String("opencv_robust");
        DetectorConfig config;
        config.markers = robust ? markers : MarkerSet::fromIds(markers.dictionary(), allMarkerIds(markers.dictionary()));
        config.passes = robust ? QStringLiteral("robust") : QStringLiteral("default");
        const std::unique_ptr<FrameDetector> openCv = FrameDetector::create(config, &message);
        if (!openCv)
            return fail(message);
        const qint64 set = store->predictionSet(method, QString::fromUtf8(QJsonDocument(config.toJson()).toJson(QJsonDocument::Compact)));
        const QSet<qint64> cached = store->framesWithPredictions(set);
        QHash<qint64, QList<Detection>> batch;
        int done = 0;
        for (const SweepFrame &f : frames) {
            ++done;
            if (cached.contains(f.frameId))
                continue;
            const FrameDetection d = openCv->detectFile(f.frameId, paths.value(f.frameId));
            QList<Detection> list;
            for (const Label &l : d.labels)
                if (l.status == LabelStatus::Auto)
                    list.append({l.markerId, boundingBox(l.corners), 1.0});
            batch.insert(f.frameId, list);
            if (progress && !progress(robust ? QStringLiteral("robust OpenCV baseline") : QStringLiteral("OpenCV baseline"), done,
                                      int(frames.size())))
                return fail(QStringLiteral("cancelled"));
        }
        if (!batch.isEmpty() && !store->savePredictions(set, batch))
            return fail(store->lastError());
        baselines.insert(method, store->predictions(set));
    }
    *result = Sweep::run(frames, model, baselines, request.options);
    return true;
}

} // namespace markerlabel
