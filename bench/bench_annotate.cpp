// Annotate throughput against a plain loop (imread + one detectMarkers) on the same threads,
// in the same run, and against the two-thread Python loop (bench/python_loop.py) where
// Debian's /usr/bin/python3 has OpenCV. Prints frames per second and the ratios. Not a test: no
// pass/fail.
//
// Every round runs each of the four in turn, so a machine whose speed drifts during the run
// (a shared host) slows all four alike; the ratios are given per round as well (median and
// range), beside the ratios of the best rounds. So are the ratios of CPU time (all threads, user
// and system), which a neighbour taking cores away from a loop does not lengthen; where they vary
// between rounds as much as the wall-time ones, the host's speed itself varied. Where both loops
// keep every core busy, the two ratios agree.
//
//   bench_annotate [--threads N] [--copies K] [--rounds R] [--python PATH]

#include "demo/demogenerator.h"
#include "detection/arucoadapter.h"
#include "detection/framedetector.h"
#include "jobs/annotatejob.h"
#include "media/importer.h"
#include "project/projectstore.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QThreadPool>
#include <QtConcurrent/QtConcurrentMap>

#include <opencv2/imgcodecs.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <optional>
#include <vector>

using namespace markerlabel;

namespace {
// Seconds of one loop: elapsed, and CPU time of all the process's threads.
struct Seconds {
    double wall = 0;
    double cpu = 0;
};

double processCpuSeconds()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const auto seconds = [](const timeval &t) { return double(t.tv_sec) + t.tv_usec / 1e6; };
    return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double plainLoopSeconds(const QStringList &files, int threads)
{
    QThreadPool pool;
    pool.setMaxThreadCount(threads);
    const int dictionary = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
    const aruco::Detector detector(dictionary, aruco::DetectorTuning{});
    QElapsedTimer timer;
    timer.start();
    QtConcurrent::blockingMap(&pool, files, [&](const QString &file) {
        const cv::Mat image = cv::imread(file.toStdString());
        std::vector<aruco::Quad> corners, rejected;
        std::vector<int> ids;
        detector.detect(image, corners, ids, rejected);
    });
    return timer.nsecsElapsed() / 1e9;
}

// The Python loop's best round, or nothing where that Python lacks OpenCV.
std::optional<Seconds> pythonLoopSeconds(const QString &python, const QStringList &files,
                                         const QString &listFile, int rounds)
{
    QFile list(listFile);
    if (!list.open(QIODevice::WriteOnly | QIODevice::Text))
        return std::nullopt;
    list.write(files.join(u'\n').toUtf8());
    list.close();
    QProcess process;
    process.start(python, {QStringLiteral(MARKERLABEL_BENCH_DIR "/python_loop.py"), listFile,
                           QString::number(rounds)});
    if (!process.waitForFinished(600'000) || process.exitCode() != 0)
        return std::nullopt;
    const QStringList fields =
        QString::fromUtf8(process.readAllStandardOutput()).trimmed().split(u' ');
    bool wallOk = false, cpuOk = false;
    const Seconds seconds{fields.value(0).toDouble(&wallOk), fields.value(2).toDouble(&cpuOk)};
    return wallOk && cpuOk ? std::optional<Seconds>(seconds) : std::nullopt;
}

// "median M, L-H" of per-round ratios (L the lowest, H the highest).
QString medianAndRange(std::vector<double> values)
{
    if (values.empty())
        return QStringLiteral("none");
    std::sort(values.begin(), values.end());
    const size_t n = values.size();
    const double median = n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
    return QStringLiteral("median %1, %2-%3")
        .arg(median, 0, 'f', 2)
        .arg(values.front(), 0, 'f', 2)
        .arg(values.back(), 0, 'f', 2);
}

Seconds annotateSeconds(const QString &dir, const QStringList &inputs, int threads, int round,
                        const QString &passes)
{
    ProjectStore store;
    QString error;
    if (!store.open(QDir(dir).filePath(QStringLiteral("bench-%1-%2.mlproj").arg(passes).arg(round)),
                    ProjectStore::OpenMode::CreateIfMissing, &error))
        qFatal("%s", qPrintable(error));
    const ImportResult imported = Importer({}).collect(inputs);
    store.addSources(imported.sources);
    store.addFrames(imported.frames);
    DetectorConfig config;
    config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
    config.passes = passes;
    AnnotateJob job(&store, FrameDetector::create(config, &error), store.framesToAnnotate(false),
                    threads);
    QEventLoop loop;
    QObject::connect(&job, &AnnotateJob::finished, &loop, &QEventLoop::quit);
    QElapsedTimer timer;
    timer.start();
    const double cpuBefore = processCpuSeconds();
    job.start();
    if (job.isRunning())
        loop.exec();
    return {timer.nsecsElapsed() / 1e9, processCpuSeconds() - cpuBefore};
}
} // namespace

int main(int argc, char *argv[])
{
    QCoreApplication app(argc, argv);
    int threads = QThread::idealThreadCount();
    int copies = 4;
    int rounds = 5;
    QString python = QStringLiteral("/usr/bin/python3");
    const QStringList args = app.arguments();
    for (int i = 1; i + 1 < args.size(); ++i) {
        if (args[i] == QLatin1String("--python"))
            python = args[i + 1];
        if (args[i] == QLatin1String("--threads"))
            threads = args[i + 1].toInt();
        if (args[i] == QLatin1String("--copies"))
            copies = args[i + 1].toInt();
        if (args[i] == QLatin1String("--rounds"))
            rounds = std::max(1, args[i + 1].toInt());
    }
    QTemporaryDir dir;
    QString error;
    const QList<DemoFrame> demo =
        DemoGenerator::generate(dir.filePath(QStringLiteral("demo")), {}, &error);
    QStringList files, inputs;
    for (int c = 0; c < copies; ++c) {
        const QString copyDir = dir.filePath(QStringLiteral("copy%1").arg(c));
        inputs << copyDir;
        for (const DemoFrame &f : demo) {
            const QString target = QDir(copyDir).filePath(f.file);
            QDir().mkpath(QFileInfo(target).absolutePath());
            QFile::copy(QDir(dir.filePath(QStringLiteral("demo"))).filePath(f.file), target);
            files << target;
        }
    }
    plainLoopSeconds(files, threads); // warm the page cache
    const QString listFile = dir.filePath(QStringLiteral("files.txt"));
    double bestLoop = 1e9, bestAnnotate = 1e9, bestRobust = 1e9;
    std::optional<double> bestPython;
    // Per round, of wall time and of CPU time.
    std::vector<double> annotatePerPython, robustPerAnnotate, cpuAnnotatePerPython,
        cpuRobustPerAnnotate;
    for (int round = 0; round < rounds; ++round) {
        bestLoop = std::min(bestLoop, plainLoopSeconds(files, threads));
        const Seconds annotate =
            annotateSeconds(dir.path(), inputs, threads, round, QStringLiteral("default"));
        const Seconds robust =
            annotateSeconds(dir.path(), inputs, threads, round, QStringLiteral("robust"));
        bestAnnotate = std::min(bestAnnotate, annotate.wall);
        bestRobust = std::min(bestRobust, robust.wall);
        robustPerAnnotate.push_back(robust.wall / annotate.wall);
        cpuRobustPerAnnotate.push_back(robust.cpu / annotate.cpu);
        // One round after one that warms the interpreter's pool (the best of the two).
        if (const std::optional<Seconds> pythonRound =
                pythonLoopSeconds(python, files, listFile, 1)) {
            bestPython = std::min(bestPython.value_or(1e9), pythonRound->wall);
            annotatePerPython.push_back(pythonRound->wall / annotate.wall);
            cpuAnnotatePerPython.push_back(pythonRound->cpu / annotate.cpu);
        }
    }
    const double loopFps = files.size() / bestLoop, annotateFps = files.size() / bestAnnotate;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("frames: %lld (1280x720 JPEG), threads: %d, OpenCV %s\n", qlonglong(files.size()),
                threads, qPrintable(aruco::openCvVersion()));
    std::printf("plain loop (imread + detectMarkers): %.1f frames/s\n", loopFps);
    std::printf("markerlabel annotate (single pass, store writes included): %.1f frames/s\n",
                annotateFps);
    std::printf("ratio annotate / plain loop: %.2f\n", annotateFps / loopFps);
    if (bestPython) {
        const double pythonFps = files.size() / *bestPython;
        std::printf("two-thread Python loop (IMREAD_GRAYSCALE + detectMarkers): %.1f frames/s\n",
                    pythonFps);
        std::printf(
            "ratio annotate / Python loop: %.2f (per round: %s; in CPU time per round: %s)\n",
            annotateFps / pythonFps, qPrintable(medianAndRange(annotatePerPython)),
            qPrintable(medianAndRange(cpuAnnotatePerPython)));
    } else {
        std::printf("two-thread Python loop: not run (%s has no OpenCV)\n", qPrintable(python));
    }
    std::printf("markerlabel annotate, robust passes: %.1f frames/s (%.2fx the single-pass time; "
                "per round: %s; in CPU time per round: %s)\n",
                files.size() / bestRobust, bestRobust / bestAnnotate,
                qPrintable(medianAndRange(robustPerAnnotate)),
                qPrintable(medianAndRange(cpuRobustPerAnnotate)));
    std::printf("peak RSS: %.0f MB\n", usage.ru_maxrss / 1024.0);
    return 0;
}
