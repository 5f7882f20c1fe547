// Peak memory of markerlabel-cli on hostile inputs against an honest bag of the same kind, in the
// same run: a JPEG header claiming 30000x30000 in a bag, 16000x16000 Bayer frames whose zeros
// compress to nothing, a chunk that unpacks to just under the largest read at once, a TIFF header
// claiming 30000x30000, and rosbag2 file compression at 30000:1. Each command runs as a child of
// its own and its peak resident memory is read with wait4. The target is 300 MB for every case;
// the table prints it beside each. Not a test: no pass/fail.
//
//   bench_hostile [--cli PATH]

#include "bagwriter.h"
#include "testsupport.h"

#include "bag/decompress.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QTemporaryDir>

#include <opencv2/core.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cstdio>

using namespace markerlabel;

extern char **environ;

namespace {
constexpr qint64 kStart = 1'700'000'000'000'000'000LL;
constexpr double kTargetMb = 300;

struct Peak {
    int code = -1;
    double megabytes = 0;
    double seconds = 0;
};

// Runs `args` (output discarded) and returns its exit code and peak RSS.
Peak measure(const QStringList &args)
{
    std::vector<QByteArray> storage;
    for (const QString &a : args)
        storage.push_back(a.toLocal8Bit());
    std::vector<char *> argv;
    for (QByteArray &a : storage)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    QElapsedTimer clock;
    clock.start();
    pid_t pid = 0;
    Peak peak;
    if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
        int status = 0;
        rusage usage{};
        wait4(pid, &status, 0, &usage);
        peak.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        peak.megabytes = double(usage.ru_maxrss) / 1024.0; // kB on Linux
    }
    peak.seconds = double(clock.elapsed()) / 1000.0;
    posix_spawn_file_actions_destroy(&actions);
    return peak;
}

test::BagMessage compressed(qint64 t, const QByteArray &data)
{
    return {"/camera/compressed", "sensor_msgs/msg/CompressedImage", t,
            test::cdrCompressedImage(t, data)};
}

// Writes the inputs into `dir` (in a process of its own: what it allocates must not count in the
// peak of the commands measured after, which a child inherits until it executes).
void makeInputs(const QString &dir)
{
    auto path = [&](const QString &name) { return QDir(dir).filePath(name); };
    // The honest baseline: 12 camera frames with markers, as JPEG in zstd chunks.
    QList<test::BagMessage> honest;
    for (int i = 0; i < 12; ++i) {
        cv::Mat frame = test::imageWithMarker(101, 120, 100 + 20 * i, 200, 1280, 720);
        honest << compressed(kStart + i * 100'000'000LL, test::encode(frame, ".jpg"));
    }
    test::writeBytes(path("honest.mcap"), test::mcapFile(honest, test::McapChunks::Zstd));
    test::writeBytes(
        path("jpeg-bomb.mcap"),
        test::mcapFile({compressed(kStart, test::imageClaiming(".jpg", 30000, 30000))}));
    QList<test::BagMessage> bayer;
    const QByteArray zeros(16000 * 16000, '\0');
    for (int i = 0; i < 6; ++i)
        bayer << test::BagMessage{
            "/camera/bayer", "sensor_msgs/msg/Image", kStart + i,
            test::cdrRawImage(kStart + i, 16000, 16000, "bayer_rggb8", 16000, zeros)};
    test::writeBytes(path("bayer-bomb.mcap"), test::mcapFile(bayer, test::McapChunks::ZstdEach));
    test::writeBytes(
        path("chunk-bomb.mcap"),
        test::mcapWithZeroChunk("/camera/compressed", decompress::kMaxBlockBytes - (1 << 20)));
    test::writeRosbag2Folder(path("file-bomb"), "file-bomb_0.mcap.zstd",
                             test::zstdOfZeros(3LL << 30), "file");
    QDir().mkpath(path("tiff"));
    test::writeBytes(path("tiff/huge.tif"), test::imageClaiming(".tif", 30000, 30000));
}
} // namespace

int main(int argc, char *argv[])
{
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    if (args.size() == 3 && args[1] == u"--make") {
        makeInputs(args[2]);
        return 0;
    }
    QString cli = QStringLiteral(MARKERLABEL_CLI);
    if (const qsizetype i = args.indexOf("--cli"); i > 0 && i + 1 < args.size())
        cli = args[i + 1];
    QTemporaryDir dir;
    auto path = [&](const QString &name) { return dir.filePath(name); };
    if (measure({QCoreApplication::applicationFilePath(), "--make", dir.path()}).code != 0)
        qFatal("cannot write the inputs into %s", qPrintable(dir.path()));

    struct Case {
        const char *name;
        QStringList args;
    };
    int project = 0;
    auto annotate = [&](const QString &input) {
        return QStringList{cli, "annotate", input, "--project",
                           path(QStringLiteral("p%1.mlproj").arg(project++))};
    };
    const QList<Case> cases{
        {"honest bag, annotate", annotate(path("honest.mcap"))},
        {"honest bag, bag-info", {cli, "bag-info", path("honest.mcap")}},
        {"JPEG claiming 30000x30000, bag-info", {cli, "bag-info", path("jpeg-bomb.mcap")}},
        {"JPEG claiming 30000x30000, annotate", annotate(path("jpeg-bomb.mcap"))},
        {"six 16000x16000 Bayer frames, annotate", annotate(path("bayer-bomb.mcap"))},
        {"chunk unpacking to 191 MiB of zeros", annotate(path("chunk-bomb.mcap"))},
        {"file compression 30000:1 (3 GB)", annotate(path("file-bomb"))},
        {"TIFF claiming 30000x30000, annotate", annotate(path("tiff"))},
    };
    std::printf("%-42s %6s %9s %9s %8s\n", "case", "exit", "peak MB", "x honest", "seconds");
    double honestMb = 0;
    bool allWithin = true;
    for (const Case &c : cases) {
        const Peak p = measure(c.args);
        if (honestMb == 0)
            honestMb = p.megabytes;
        allWithin = allWithin && p.megabytes <= kTargetMb;
        std::printf("%-42s %6d %9.0f %9.2f %8.2f%s\n", c.name, p.code, p.megabytes,
                    p.megabytes / honestMb, p.seconds, p.megabytes <= kTargetMb ? "" : "  over");
    }
    std::printf("target: every case at most %.0f MB peak: %s\n", kTargetMb,
                allWithin ? "met" : "NOT met");
    return 0;
}
