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
#include <QEventLoop>
#include <QMutex>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include <atomic>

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
using DetectFn = std::function<QList<Detection>(const SweepFrame &, QString *frameError, bool *fatal)>;

// Runs `detect` over `todo` on a worker thread while this (the store's) thread keeps handling
// events, reports progress and writes what is done to the cache set `setId` as it arrives, so
// the window stays responsive and an interrupted run keeps its results.
bool detectInBackground(ProjectStore *store, qint64 setId, const QList<SweepFrame> &todo, const DetectFn &detect,
                        const QString &what, const SweepRunner::Progress &progress, QStringList *problems, QString *error)
{
    std::atomic<int> done{0};
    std::atomic<bool> cancel{false};
    QMutex mutex;
    QHash<qint64, QList<Detection>> pending;
    QStringList frameProblems;
    QString fatalError;
    QFuture<void> worker = QtConcurrent::run([&] {
        for (const SweepFrame &f : todo) {
            if (cancel.load())
                break;
            QString frameError;
            bool fatal = false;
            const QList<Detection> list = detect(f, &frameError, &fatal);
            QMutexLocker lock(&mutex);
            if (fatal) {
                fatalError = frameError;
                return;
            }
            if (frameError.isEmpty())
                pending.insert(f.frameId, list);
            else
                frameProblems << frameError;
            ++done;
        }
    });
    bool cancelled = false;
    auto flush = [&] {
        QHash<qint64, QList<Detection>> batch;
        {
            QMutexLocker lock(&mutex);
            batch.swap(pending);
        }
        return batch.isEmpty() || store->savePredictions(setId, batch);
    };
    while (!worker.isFinished()) {
        QEventLoop loop;
        QTimer::singleShot(40, &loop, &QEventLoop::quit);
        loop.exec();
        if (progress && !progress(what, done.load(), int(todo.size())) && !cancelled) {
            cancelled = true;
            cancel.store(true);
        }
        if (!flush()) {
            cancel.store(true);
            worker.waitForFinished();
            *error = store->lastError();
            return false;
        }
    }
    const bool saved = flush();
    if (problems)
        *problems << frameProblems;
    if (!fatalError.isEmpty()) {
        *error = fatalError;
        return false;
    }
    if (!saved) {
        *error = store->lastError();
        return false;
    }
    if (cancelled) {
        *error = QStringLiteral("cancelled; the detections so far are cached");
        return false;
    }
    return true;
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
    const MarkerSet markers = store->markerSetOrDefault();

    // The frames and their ground truth.
    QSet<QString> exportTest;
    QMap<int, QString> exportNames;
    if (request.frames == SweepFrames::Export) {
        QString why;
        const std::optional<ExportManifest> manifest = ExportManifest::read(request.exportDir, &why);
        if (!manifest)
            return fail(why);
        for (const ManifestImage &image : manifest->images)
            if (image.split == QLatin1String("test") && image.augmentation.isEmpty())
                exportTest.insert(image.frame);
        QFile yaml(QDir(request.exportDir).filePath(QStringLiteral("data.yaml")));
        if (yaml.open(QIODevice::ReadOnly))
            if (auto parsed = YoloFormatIo::readDataYaml(QString::fromUtf8(yaml.readAll()), nullptr))
                exportNames = parsed->names;
    }
    const QHash<qint64, QList<Label>> allLabels = store->labelsByFrame();
    QList<SweepFrame> frames;
    int truthLabels = 0, truthFromRobust = 0;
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
            if (l.status == LabelStatus::Accepted) {
                frame.truth.append({l.markerId, boundingBox(l.corners)});
                ++truthLabels;
                // Pass lists name every pass that read it ("default+soft_half"); without "default",
                // only the robust passes did.
                const QStringList passes = l.pass.split(u'+');
                truthFromRobust += l.source == LabelSource::Aruco && !passes.contains(QLatin1String("default")) ? 1 : 0;
            }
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
        QList<SweepFrame> todo;
        for (const SweepFrame &f : frames)
            if (!cached.contains(f.frameId))
                todo << f;
        OnnxDetector *net = detector.get(); // used by the worker thread only while it runs
        const QString modelPath = request.model;
        const double nms = request.nmsIou;
        const DetectFn detect = [&, net](const SweepFrame &f, QString *frameError, bool *fatal) {
            QList<Detection> list;
            for (const ModelDetection &d : net->detect(paths.value(f.frameId), floor, nms, frameError)) {
                if (!classes.contains(d.classIndex)) {
                    *frameError = QStringLiteral("%1: the model output class %2, which has no name").arg(modelPath).arg(d.classIndex);
                    *fatal = true;
                    return list;
                }
                list.append({classes.value(d.classIndex), d.box, d.confidence});
            }
            *fatal = frameError->startsWith(modelPath); // the model itself is unusable
            return list;
        };
        QStringList frameProblems;
        if (!detectInBackground(store, set, todo, detect, QStringLiteral("inference"), progress, &frameProblems, &message))
            return fail(message);
        if (problems)
            *problems << frameProblems;
        model = store->predictions(set);
        if (!frames.isEmpty() && frameProblems.size() >= frames.size() && model.isEmpty())
            return fail(QStringLiteral("%1 could not process any of the %2 frames (first: %3)")
                            .arg(request.model)
                            .arg(frames.size())
                            .arg(frameProblems.value(0)));
    } else {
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
        QList<SweepFrame> todo;
        for (const SweepFrame &f : frames)
            if (!cached.contains(f.frameId))
                todo << f;
        const FrameDetector *detectorPtr = openCv.get();
        const DetectFn detect = [&, detectorPtr](const SweepFrame &f, QString *, bool *) {
            QList<Detection> list;
            for (const Label &l : detectorPtr->detectFile(f.frameId, paths.value(f.frameId)).labels)
                if (l.status == LabelStatus::Auto)
                    list.append({l.markerId, boundingBox(l.corners), 1.0});
            return list;
        };
        if (!detectInBackground(store, set, todo, detect,
                                robust ? QStringLiteral("robust OpenCV baseline") : QStringLiteral("OpenCV baseline"), progress,
                                problems, &message))
            return fail(message);
        baselines.insert(method, store->predictions(set));
    }
    SweepOptions options = request.options;
    options.modelEvaluated = true; // by the model or from the predictions folder, perhaps with no detection at all
    *result = Sweep::run(frames, model, baselines, options);
    result->truthLabels = truthLabels;
    result->truthFromRobustPasses = truthFromRobust;
    return true;
}

} // namespace markerlabel
