// Assist throughput on camera-like 1280x720 frames: a first run (inference, then the detector
// inside every proposed box), the share of time in each, and a second run (everything from the
// cache), against a plain OpenCV DNN loop (imread, letterbox blob, forward) over the same frames in
// the same run. Not a test: no pass/fail.
//
//   bench_assist [--frames N] [--model M.onnx] [--conf T] [--keep DIR]

#include "demo/demogenerator.h"
#include "detection/framedetector.h"
#include "evaluation/onnxdetector.h"
#include "jobs/annotatejob.h"
#include "jobs/assistjob.h"
#include "media/importer.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>

#include <cstdio>

#include <sys/resource.h>

using namespace markerlabel;

namespace {
bool runToEnd(Job &job)
{
    QSignalSpy finished(&job, &Job::finished);
    job.start();
    return !finished.isEmpty() || finished.wait(24 * 3600 * 1000);
}

// What any program running the model does per frame, and nothing more.
double plainInferenceSeconds(const QString &model, const QStringList &files)
{
    QString error;
    const std::unique_ptr<OnnxDetector> net = OnnxDetector::load(model, &error);
    if (!net)
        qFatal("%s", qPrintable(error));
    QElapsedTimer timer;
    timer.start();
    for (const QString &file : files)
        net->detect(file, 0.1, 0.7, &error);
    return timer.nsecsElapsed() / 1e9;
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    QCommandLineParser parser;
    parser.addOption({QStringLiteral("frames"), QStringLiteral("Frames (default 1000)."),
                      QStringLiteral("N"), QStringLiteral("1000")});
    parser.addOption(
        {QStringLiteral("model"), QStringLiteral("ONNX model."), QStringLiteral("M"),
         QStringLiteral(MARKERLABEL_SOURCE_DIR "/tests/data/assist/marker_detector.onnx")});
    parser.addOption({QStringLiteral("conf"), QStringLiteral("Threshold (default 0.3)."),
                      QStringLiteral("T"), QStringLiteral("0.3")});
    parser.addOption({QStringLiteral("keep"), QStringLiteral("Render into DIR and keep it."),
                      QStringLiteral("DIR")});
    parser.addHelpOption();
    parser.process(app);
    QTemporaryDir temp;
    const QString dir =
        parser.isSet(QStringLiteral("keep")) ? parser.value(QStringLiteral("keep")) : temp.path();
    const QString model = parser.value(QStringLiteral("model"));
    CameraSetOptions options;
    options.seed = 201;
    options.frames = parser.value(QStringLiteral("frames")).toInt();
    options.sequences = 0;
    options.backgrounds =
        DemoGenerator::backgroundPhotos(QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
    QString error;
    if (!QFile::exists(QDir(dir).filePath("cam/ground_truth.json")) &&
        DemoGenerator::generateCameraSet(QDir(dir).filePath("cam"), options, &error).isEmpty())
        qFatal("%s (install opencv-doc for the backgrounds)", qPrintable(error));
    ProjectStore store;
    QFile::remove(QDir(dir).filePath("bench.mlproj"));
    if (!store.open(QDir(dir).filePath("bench.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                    &error))
        qFatal("%s", qPrintable(error));
    store.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll")));
    const ImportResult imported = Importer({}).collect({QDir(dir).filePath("cam")});
    store.addSources(imported.sources);
    store.addFrames(imported.frames);
    DetectorConfig config;
    config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
    AnnotateJob annotate(&store, FrameDetector::create(config, &error),
                         store.framesToAnnotate(false), 2);
    runToEnd(annotate);
    QStringList files;
    for (const Frame &f : store.frames())
        files << store.absolutePath(f.path);

    AssistRequest request;
    request.model = model;
    request.frames = AssistFrames::All;
    request.confidence = parser.value(QStringLiteral("conf")).toDouble();
    QElapsedTimer timer;
    timer.start();
    AssistJob first(&store, request);
    runToEnd(first);
    const double firstSeconds = timer.nsecsElapsed() / 1e9;
    if (first.hasFailed())
        qFatal("%s", qPrintable(first.errorString()));
    const AssistSummary s = first.summary();
    timer.restart();
    AssistJob second(&store, request);
    runToEnd(second);
    const double secondSeconds = timer.nsecsElapsed() / 1e9;
    const double plain = plainInferenceSeconds(model, files);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double busy = s.inferenceSeconds + s.verificationSeconds;
    std::printf("%d frames, %d suggestions (%d verified, %d corrected, %d unverified)\n", s.frames,
                s.suggestions, s.verified, s.corrected, s.unverified);
    std::printf("first run:  %.1f s, %.1f frames/s; inference %.0f %%, verification %.0f %%\n",
                firstSeconds, s.frames / firstSeconds, 100 * s.inferenceSeconds / busy,
                100 * s.verificationSeconds / busy);
    std::printf("plain DNN loop: %.1f s, %.1f frames/s; first run / plain loop = %.2f\n", plain,
                files.size() / plain, firstSeconds / plain);
    std::printf("second run (cached): %.1f s, %.1f frames/s, %d inferred\n", secondSeconds,
                s.frames / secondSeconds, second.summary().inferred);
    std::printf("peak memory: %ld MB\n", usage.ru_maxrss / 1024);
    return 0;
}
