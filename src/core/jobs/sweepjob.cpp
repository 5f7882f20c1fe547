#include "jobs/sweepjob.h"

#include "files/contenthash.h"

#include "detection/framedetector.h"
#include "evaluation/onnxdetector.h"
#include "evaluation/predictionreader.h"
#include "export/exportmanifest.h"
#include "export/framecheck.h"
#include "export/yoloformat.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QJsonDocument>
#include <QMutex>

namespace markerlabel {

namespace {
// Cached predictions are keyed by content, never by name, size and time: a model or a
// predictions file copied over with `cp -p` keeps all three.
QString fingerprintOfModel(const QString &path, QString *error)
{
    QString problem;
    const std::optional<QByteArray> sha = fileSha256(path, &problem);
    if (!sha) {
        *error = QStringLiteral("cannot read model %1: %2").arg(path, problem);
        return {};
    }
    return QStringLiteral("sha256=%1").arg(QString::fromLatin1(*sha));
}

QString fingerprintOfFolder(const QString &dir)
{
    QStringList entries;
    QDirIterator it(dir, {QStringLiteral("*.txt")}, QDir::Files);
    while (it.hasNext()) {
        const QString file = it.next();
        QString ignored;
        entries << QStringLiteral("%1|%2").arg(
            QFileInfo(file).fileName(),
            QString::fromLatin1(fileContentHash(file, &ignored).value_or("unreadable")));
    }
    entries.sort();
    return QStringLiteral("content=%1")
        .arg(QString::fromLatin1(contentHash(entries.join(u'\n').toUtf8())));
}

// Model class index -> marker ID, from class names (an integer name is the ID, otherwise a
// class name of the project); without names, the project's own class indices.
QHash<int, int> classMap(const QMap<int, QString> &names, const MarkerSet &markers, QString *error)
{
    if (!names.isEmpty())
        return markers.markerIdsOfClassNames(names, error);
    QHash<int, int> map;
    for (const MarkerClass &c : markers.classes())
        map.insert(c.classIndex, c.markerId);
    return map;
}

// The ground truth an export's label file holds for one of its images (images/<split>/x.jpg ->
// labels/<split>/x.txt, as Ultralytics pairs them), in the frame's pixels; nullopt with the
// problem, naming the file and line, when it cannot be read.
std::optional<QList<GroundTruthMarker>> exportedTruth(const QString &folder, const QString &image,
                                                      QSize size, const QHash<int, int> &classes,
                                                      QString *problem)
{
    QString relative = image;
    relative.replace(0, int(qstrlen("images/")), QStringLiteral("labels/"));
    const QString path =
        QDir(folder).filePath(relative.left(relative.lastIndexOf(u'.')) + QStringLiteral(".txt"));
    QString error;
    const auto lines = YoloFormatIo::readTextLines(path, &error);
    if (!lines) {
        *problem = QStringLiteral("%1: %2").arg(path, error);
        return std::nullopt;
    }
    QList<GroundTruthMarker> truth;
    for (const YoloFormatIo::TextLine &line : *lines) {
        const std::optional<YoloLabel> label = YoloFormatIo::parseLine(line.text, size, &error);
        if (!label || !classes.contains(label->classIndex)) {
            *problem = QStringLiteral("%1:%2: %3")
                           .arg(path)
                           .arg(line.number)
                           .arg(label ? QStringLiteral("class %1 is not in the data.yaml's names")
                                            .arg(label->classIndex)
                                      : error);
            return std::nullopt;
        }
        truth.append({classes.value(label->classIndex), boundingBox(label->corners)});
    }
    return truth;
}

// Runs on the worker: detections of one frame, or a problem with it (`fatal`: stop everything).
// `note` says where a model's output was cut to its limits.
using DetectFn = std::function<QList<Detection>(const SweepFrame &, QString *frameError,
                                                QString *note, bool *fatal)>;

constexpr int kFlushMs = 40; // how often detections reach the cache and progress the view
} // namespace

struct SweepJob::Stage {
    QString title;
    qint64 setId = 0;
    QList<SweepFrame> todo; // the frames the cache does not have yet
    DetectFn detect;
    bool isModel = false;
};

struct SweepJob::Plan {
    MarkerSet markers;
    QList<SweepFrame> frames;
    QList<PredictionFrame> predictionFrames;
    QHash<qint64, QString> paths;
    QMap<int, QString> exportNames;
    int truthLabels = 0;
    int truthFromRobust = 0;
    double floor = 0.25;
    QList<Stage> stages;
    qint64 modelSet = -1; // -1: the model's detections come from a predictions folder
    QHash<qint64, QList<Detection>> folderDetections;
    QList<std::pair<QString, qint64>> baselineSets; // method -> cache set
};

struct SweepJob::Shared {
    QMutex mutex;
    QHash<qint64, QHash<qint64, QList<Detection>>> pending; // set -> frame -> detections
    QStringList problems;
    int modelProblems = 0;
    QString fatalError;
    QString title;
    int done = 0;
    int total = 0;
};

SweepJob::SweepJob(ProjectStore *store, SweepRequest request, QObject *parent)
    : Job(tr("Evaluating"), parent)
    , m_store(store)
    , m_request(std::move(request))
{
    m_flushTimer.setInterval(kFlushMs);
    connect(&m_flushTimer, &QTimer::timeout, this, &SweepJob::flush);
}

SweepJob::~SweepJob() = default;

void SweepJob::run()
{
    m_plan = std::make_unique<Plan>();
    m_shared = std::make_shared<Shared>();
    QString error;
    if (!prepare(&error) || !addModelStage(&error) || !addBaselineStages(&error))
        return fail(error);
    const QList<Stage> stages = m_plan->stages;
    const std::shared_ptr<Shared> shared = m_shared;
    m_flushTimer.start();
    runOnWorker<bool>(
        [stages, shared](const JobContext &context) {
            for (const Stage &stage : stages) {
                {
                    QMutexLocker lock(&shared->mutex);
                    shared->title = stage.title;
                    shared->done = 0;
                    shared->total = int(stage.todo.size());
                }
                for (const SweepFrame &f : stage.todo) {
                    if (context.isCancelled())
                        return false;
                    QString frameError, note;
                    bool fatal = false;
                    const QList<Detection> list = stage.detect(f, &frameError, &note, &fatal);
                    QMutexLocker lock(&shared->mutex);
                    if (!note.isEmpty())
                        shared->problems << note;
                    if (fatal) {
                        shared->fatalError = frameError;
                        return false;
                    }
                    if (frameError.isEmpty()) {
                        shared->pending[stage.setId].insert(f.frameId, list);
                    } else {
                        shared->problems << frameError;
                        shared->modelProblems += stage.isModel ? 1 : 0;
                    }
                    ++shared->done;
                }
            }
            return true;
        },
        [this](bool) { onWorkerDone(); });
}

bool SweepJob::prepare(QString *error)
{
    const SweepRequest &request = m_request;
    Plan &plan = *m_plan;
    if (request.model.isEmpty() == request.predictionsDir.isEmpty()) {
        *error = tr("give either a model or a predictions folder");
        return false;
    }
    plan.markers = m_store->markerSetOrDefault();
    QHash<QString, QString> exportTest; // frame -> its image in the export's test split
    QHash<int, int> exportClasses;
    if (request.frames == SweepFrames::Export) {
        const std::optional<ExportManifest> manifest =
            ExportManifest::read(request.exportDir, error);
        if (!manifest)
            return false;
        for (const ManifestImage &image : manifest->images)
            if (image.split == QLatin1String("test") && image.augmentation.isEmpty())
                exportTest.insert(image.frame, image.image);
        plan.exportNames = ExportManifest::classNamesOf(request.exportDir);
        exportClasses = classMap(plan.exportNames, plan.markers, error);
        if (exportClasses.isEmpty()) {
            *error = QStringLiteral("%1: %2").arg(request.exportDir, *error);
            return false;
        }
    }
    const QHash<qint64, QList<Label>> allLabels = m_store->labelsByFrame();
    for (const Frame &f : m_store->frames()) {
        const bool reviewed =
            f.reviewState == ReviewState::Reviewed || f.reviewState == ReviewState::Negative;
        const bool wanted = request.frames == SweepFrames::Reviewed ? reviewed
                            : request.frames == SweepFrames::Test
                                ? reviewed && f.split == QLatin1String("test")
                                : exportTest.contains(f.displayName);
        if (!wanted)
            continue;
        // Its ground truth and any cached detections are of the image as annotated.
        if (imageChangedSince(f, m_store->absolutePath(f.path))) {
            m_problems << tr("%1: the image changed since it was annotated; left out of the "
                             "evaluation (annotate the project again)")
                              .arg(f.displayName);
            continue;
        }
        SweepFrame frame{f.id, f.displayName, f.sharpness, {}};
        if (request.frames == SweepFrames::Export) {
            // The export's test split is judged by the labels it holds, as `yolo val` would.
            QString problem;
            const auto truth = exportedTruth(request.exportDir, exportTest.value(f.displayName),
                                             QSize(f.width, f.height), exportClasses, &problem);
            if (!truth) {
                m_problems << problem + tr("; left out of the evaluation");
                continue;
            }
            frame.truth = *truth;
        } else {
            for (const Label &l : allLabels.value(f.id))
                if (l.status == LabelStatus::Accepted)
                    frame.truth.append({l.markerId, boundingBox(l.corners)});
        }
        countTruth(frame, allLabels.value(f.id));
        plan.frames << frame;
        plan.predictionFrames.append({f.id, f.displayName, QSize(f.width, f.height)});
        plan.paths.insert(f.id, m_store->absolutePath(f.path));
    }
    if (plan.frames.isEmpty()) {
        *error = request.frames == SweepFrames::Test
                     ? tr("no reviewed frames in a test split: export the project first, or use "
                          "--frames reviewed")
                 : request.frames == SweepFrames::Export
                     ? tr("%1: no frame of its test split is in the project").arg(request.exportDir)
                     : tr("no frames with reviewed ground truth to evaluate on");
        return false;
    }
    if (!request.options.thresholds.isEmpty())
        plan.floor = *std::min_element(request.options.thresholds.cbegin(),
                                       request.options.thresholds.cend());
    return true;
}

// Counts a frame's ground truth, and how much of it only the robust passes read: a truth marker
// whose project label came from ArUco without the "default" pass (pass lists name every pass that
// read it, "default+soft_half").
void SweepJob::countTruth(const SweepFrame &frame, const QList<Label> &projectLabels)
{
    for (const GroundTruthMarker &truth : frame.truth) {
        ++m_plan->truthLabels;
        for (const Label &l : projectLabels) {
            if (l.markerId != truth.markerId || l.status == LabelStatus::Rejected ||
                l.status == LabelStatus::Suggested)
                continue;
            m_plan->truthFromRobust +=
                l.source == LabelSource::Aruco &&
                        !l.pass.split(u'+').contains(QLatin1String("default"))
                    ? 1
                    : 0;
            break;
        }
    }
}

// The model's detections: inference on the frames the cache lacks, or a predictions folder read
// now.
bool SweepJob::addModelStage(QString *error)
{
    Plan &plan = *m_plan;
    QString message;
    if (m_request.model.isEmpty()) {
        const QHash<int, int> classes = classMap(plan.exportNames, plan.markers, error);
        if (classes.isEmpty())
            return false;
        const PredictionReadResult read =
            PredictionReader::read(m_request.predictionsDir, plan.predictionFrames, classes);
        if (!read.error.isEmpty()) {
            *error = read.error;
            return false;
        }
        m_problems << read.problems;
        const qint64 set = m_store->predictionSet(QStringLiteral("predictions"),
                                                  fingerprintOfFolder(m_request.predictionsDir));
        m_store->savePredictions(set, read.detections);
        plan.folderDetections = read.detections;
        return true;
    }
    std::shared_ptr<OnnxDetector> net = OnnxDetector::load(m_request.model, &message);
    if (!net) {
        *error = message;
        return false;
    }
    const QHash<int, int> classes =
        classMap(net->names().isEmpty() ? plan.exportNames : net->names(), plan.markers, &message);
    if (classes.isEmpty()) {
        *error = QStringLiteral("%1: %2").arg(m_request.model, message);
        return false;
    }
    Stage stage;
    stage.title = tr("Model inference");
    stage.isModel = true;
    const QString fingerprint = fingerprintOfModel(m_request.model, error);
    if (fingerprint.isEmpty())
        return false;
    stage.setId = plan.modelSet = m_store->predictionSet(
        QStringLiteral("model"), fingerprint + QStringLiteral("|floor=%1").arg(plan.floor));
    const QSet<qint64> cached = m_store->framesWithPredictions(stage.setId);
    for (const SweepFrame &f : plan.frames)
        if (!cached.contains(f.frameId))
            stage.todo << f;
    const QHash<qint64, QString> paths = plan.paths;
    const QString modelPath = m_request.model;
    const double floor = plan.floor, nms = m_request.nmsIou;
    // The detector is used by the worker alone while the job runs.
    stage.detect = [net, classes, paths, modelPath, floor,
                    nms](const SweepFrame &f, QString *frameError, QString *note, bool *fatal) {
        QList<Detection> list;
        for (const ModelDetection &d :
             net->detect(paths.value(f.frameId), floor, nms, frameError, note)) {
            if (!classes.contains(d.classIndex)) {
                *frameError = QStringLiteral("%1: the model output class %2, which has no name")
                                  .arg(modelPath)
                                  .arg(d.classIndex);
                *fatal = true;
                return list;
            }
            list.append({classes.value(d.classIndex), d.box, d.confidence, std::nullopt});
        }
        *fatal = frameError->startsWith(modelPath); // the model itself is unusable
        return list;
    };
    plan.stages << stage;
    return true;
}

// Plain OpenCV with every ID of the dictionary (a misread ID counts against it, as in the
// paper), and MarkerLabel's robust passes with the project's whitelist (automatic labels only).
bool SweepJob::addBaselineStages(QString *error)
{
    Plan &plan = *m_plan;
    for (const QString &method :
         {QStringLiteral("opencv_default"), QStringLiteral("opencv_robust")}) {
        const bool robust = method == QLatin1String("opencv_robust");
        DetectorConfig config;
        config.markers = robust ? plan.markers
                                : MarkerSet::fromIds(plan.markers.dictionary(),
                                                     allMarkerIds(plan.markers.dictionary()));
        config.passes = robust ? QStringLiteral("robust") : QStringLiteral("default");
        std::shared_ptr<const FrameDetector> openCv = FrameDetector::create(config, error);
        if (!openCv)
            return false;
        Stage stage;
        stage.title = robust ? tr("Robust OpenCV baseline") : tr("OpenCV baseline");
        stage.setId = m_store->predictionSet(
            method,
            QString::fromUtf8(QJsonDocument(config.toJson()).toJson(QJsonDocument::Compact)));
        plan.baselineSets.append({method, stage.setId});
        const QSet<qint64> cached = m_store->framesWithPredictions(stage.setId);
        for (const SweepFrame &f : plan.frames)
            if (!cached.contains(f.frameId))
                stage.todo << f;
        const QHash<qint64, QString> paths = plan.paths;
        stage.detect = [openCv, paths](const SweepFrame &f, QString *, QString *, bool *) {
            QList<Detection> list;
            for (const Label &l : openCv->detectFile(f.frameId, paths.value(f.frameId)).labels)
                if (l.status == LabelStatus::Auto)
                    list.append({l.markerId, boundingBox(l.corners), 1.0, std::nullopt});
            return list;
        };
        plan.stages << stage;
    }
    return true;
}

// On the store's thread: what the worker finished goes into the cache, progress to the view.
void SweepJob::flush()
{
    QHash<qint64, QHash<qint64, QList<Detection>>> batch;
    QString title;
    int done = 0, total = 0;
    {
        QMutexLocker lock(&m_shared->mutex);
        batch.swap(m_shared->pending);
        title = m_shared->title;
        done = m_shared->done;
        total = m_shared->total;
    }
    for (auto it = batch.cbegin(); it != batch.cend() && !m_storeFailed; ++it)
        if (!m_store->savePredictions(it.key(), it.value())) {
            m_storeFailed = true;
            cancel();
        }
    if (!title.isEmpty()) {
        setTitle(title);
        emit progress(done, total);
    }
}

void SweepJob::onWorkerDone()
{
    m_flushTimer.stop();
    flush();
    const Plan &plan = *m_plan;
    QString fatalError;
    int modelProblems = 0;
    {
        QMutexLocker lock(&m_shared->mutex);
        m_problems << m_shared->problems;
        fatalError = m_shared->fatalError;
        modelProblems = m_shared->modelProblems;
    }
    if (!fatalError.isEmpty())
        return fail(fatalError);
    if (m_storeFailed)
        return fail(m_store->lastError());
    if (isCancelled())
        return fail(tr("cancelled; the detections so far are cached"));
    QHash<qint64, QList<Detection>> model = plan.folderDetections;
    if (plan.modelSet >= 0) {
        model = m_store->predictions(plan.modelSet);
        if (modelProblems >= plan.frames.size() && model.isEmpty())
            return fail(tr("%1 could not process any of the %2 frames (first: %3)")
                            .arg(m_request.model)
                            .arg(plan.frames.size())
                            .arg(m_problems.value(0)));
    }
    QHash<QString, QHash<qint64, QList<Detection>>> baselines;
    for (const auto &[method, set] : plan.baselineSets)
        baselines.insert(method, m_store->predictions(set));
    SweepOptions options = m_request.options;
    options.modelEvaluated =
        true; // by the model or from the predictions folder, perhaps with no detection at all
    m_result = Sweep::run(plan.frames, model, baselines, options);
    m_result.truthLabels = plan.truthLabels;
    m_result.truthFromRobustPasses = plan.truthFromRobust;
    complete();
}

} // namespace markerlabel
