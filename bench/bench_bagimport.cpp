// Annotating frames from a ROS bag against annotating the same frames from a folder of image
// files, in the same run: raw `rgb8` Image messages (bag) vs PNG files (folder), and JPEG
// CompressedImage messages vs the JPEG files; rosbag2 MCAP with zstd chunks (its zstd_fast
// preset). Each case runs in a child process, which reports its time and peak memory. Not a
// test: no pass/fail.
//
//   bench_bagimport [--frames N] [--threads N]

#include "demo/demogenerator.h"
#include "detection/framedetector.h"
#include "jobs/annotatepipeline.h"
#include "project/projectstore.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtEndian>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/resource.h>
#include <zlib.h>
#include <zstd.h>

#include <cstdio>

using namespace markerlabel;

namespace {
// A minimal MCAP writer (https://mcap.dev/spec) for the benchmark's bags: schema and channel
// records, zstd chunks of about 768 KiB, no summary (the importer does not need one).
class McapWriter
{
public:
    explicit McapWriter(const QString &file)
        : m_file(file)
    {
        if (!m_file.open(QIODevice::WriteOnly))
            qFatal("cannot write %s", qPrintable(file));
        m_file.write(kMagic);
        writeRecord(m_file, 0x01, string("ros2") + string("bench_bagimport"));
    }
    void addChannel(quint16 id, const QString &type, const QString &topic)
    {
        writeRecord(m_file, 0x03, u16(id) + string(type.toUtf8()) + string("ros2msg") + string(""));
        writeRecord(m_file, 0x04,
                    u16(id) + u16(id) + string(topic.toUtf8()) + string("cdr") + u32(0));
    }
    void addMessage(quint16 channel, qint64 time, const QByteArray &cdr)
    {
        QByteArray content = u16(channel) + u32(0) + u64(time) + u64(time) + cdr;
        QByteArray record = char(0x05) + u64(quint64(content.size())) + content;
        m_chunk += record;
        if (m_chunk.size() >= 768 * 1024)
            flush();
    }
    void finish()
    {
        flush();
        writeRecord(m_file, 0x0F, u32(0));
        writeRecord(m_file, 0x02, u64(0) + u64(0) + u32(0));
        m_file.write(kMagic);
        m_file.close();
    }

    static QByteArray u16(quint16 v) { return bytes(qToLittleEndian(v)); }
    static QByteArray u32(quint32 v) { return bytes(qToLittleEndian(v)); }
    static QByteArray u64(quint64 v) { return bytes(qToLittleEndian(v)); }
    static QByteArray string(const QByteArray &s) { return u32(quint32(s.size())) + s; }

private:
    template<typename T> static QByteArray bytes(T v)
    {
        return QByteArray(reinterpret_cast<const char *>(&v), sizeof v);
    }
    static void writeRecord(QFile &f, char opcode, const QByteArray &content)
    {
        f.write(QByteArray(1, opcode) + u64(quint64(content.size())) + content);
    }
    void flush()
    {
        if (m_chunk.isEmpty())
            return;
        QByteArray packed(qsizetype(ZSTD_compressBound(size_t(m_chunk.size()))), Qt::Uninitialized);
        packed.resize(qsizetype(ZSTD_compress(packed.data(), size_t(packed.size()),
                                              m_chunk.constData(), size_t(m_chunk.size()), 1)));
        const quint32 crc = quint32(
            crc32(0, reinterpret_cast<const Bytef *>(m_chunk.constData()), uInt(m_chunk.size())));
        writeRecord(m_file, 0x06,
                    u64(0) + u64(0) + u64(quint64(m_chunk.size())) + u32(crc) + string("zstd") +
                        u64(quint64(packed.size())) + packed);
        m_chunk.clear();
    }
    inline static const QByteArray kMagic{"\x89MCAP0\r\n", 8};
    QFile m_file;
    QByteArray m_chunk;
};

QByteArray cdrString(QByteArray payload, const QByteArray &text)
{
    while (payload.size() % 4)
        payload += '\0';
    return payload + McapWriter::u32(quint32(text.size() + 1)) + text + '\0';
}

QByteArray cdrHeader(qint64 time)
{
    return McapWriter::u32(quint32(time / 1'000'000'000)) +
           McapWriter::u32(quint32(time % 1'000'000'000));
}

QByteArray cdrImage(qint64 time, const cv::Mat &bgr)
{
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    QByteArray p = cdrString(cdrHeader(time), "camera");
    while (p.size() % 4)
        p += '\0';
    p += McapWriter::u32(quint32(rgb.rows)) + McapWriter::u32(quint32(rgb.cols));
    p = cdrString(p, "rgb8");
    p += '\0';
    while (p.size() % 4)
        p += '\0';
    const quint32 step = quint32(rgb.cols * 3);
    p += McapWriter::u32(step) + McapWriter::u32(step * quint32(rgb.rows));
    p += QByteArray(reinterpret_cast<const char *>(rgb.data), qsizetype(step) * rgb.rows);
    return QByteArray("\0\x01\0\0", 4) + p;
}

QByteArray cdrCompressed(qint64 time, const std::vector<uchar> &jpeg)
{
    QByteArray p = cdrString(cdrString(cdrHeader(time), "camera"), "jpeg");
    while (p.size() % 4)
        p += '\0';
    p += McapWriter::u32(quint32(jpeg.size()));
    p += QByteArray(reinterpret_cast<const char *>(jpeg.data()), qsizetype(jpeg.size()));
    return QByteArray("\0\x01\0\0", 4) + p;
}

// The four inputs: the same N unique frames as a raw bag, a PNG folder, a JPEG bag, a JPEG folder.
void writeInputs(const QString &dir, int frames)
{
    QString error;
    DemoOptions demo;
    const QString demoDir = QDir(dir).filePath("demo");
    const QList<DemoFrame> base = DemoGenerator::generate(demoDir, demo, &error);
    if (base.isEmpty())
        qFatal("%s", qPrintable(error));
    QDir().mkpath(QDir(dir).filePath("png"));
    QDir().mkpath(QDir(dir).filePath("jpeg"));
    McapWriter raw(QDir(dir).filePath("raw.mcap"));
    McapWriter compressed(QDir(dir).filePath("jpeg.mcap"));
    raw.addChannel(1, "sensor_msgs/msg/Image", "/camera/image_raw");
    compressed.addChannel(1, "sensor_msgs/msg/CompressedImage", "/camera/image_raw/compressed");
    const qint64 start = 1700000000000000000;
    std::vector<uchar> png, jpeg;
    for (int i = 0; i < frames; ++i) {
        cv::Mat image =
            cv::imread(QDir(demoDir).filePath(base[i % base.size()].file).toStdString());
        // Every frame unique, also after JPEG (a folder import drops repeated files).
        image(cv::Rect(0, 0, 16, 16)).setTo(cv::Scalar(i % 256, (i / 256) * 16, 128));
        const qint64 time = start + qint64(i) * 33'333'333;
        raw.addMessage(1, time, cdrImage(time, image));
        cv::imencode(".png", image, png, {cv::IMWRITE_PNG_COMPRESSION, 1});
        cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
        compressed.addMessage(1, time, cdrCompressed(time, jpeg));
        const QString name = QStringLiteral("frame_%1").arg(i, 6, 10, QChar(u'0'));
        QFile p(QDir(dir).filePath("png/" + name + ".png"));
        p.open(QIODevice::WriteOnly);
        p.write(reinterpret_cast<const char *>(png.data()), qint64(png.size()));
        QFile j(QDir(dir).filePath("jpeg/" + name + ".jpg"));
        j.open(QIODevice::WriteOnly);
        j.write(reinterpret_cast<const char *>(jpeg.data()), qint64(jpeg.size()));
    }
    raw.finish();
    compressed.finish();
}

// One case, in this process: annotate `input` into a fresh project; prints "seconds frames MB".
int runCase(const QString &input, const QString &project, int threads)
{
    ProjectStore store;
    QString error;
    if (!store.open(project, ProjectStore::OpenMode::CreateIfMissing, &error))
        qFatal("%s", qPrintable(error));
    DetectorConfig config;
    config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
    AnnotatePipelineOptions options;
    options.inputs = {input};
    options.threads = threads;
    AnnotatePipeline job(&store, FrameDetector::create(config, &error), options);
    QElapsedTimer timer;
    timer.start();
    QEventLoop loop;
    QObject::connect(&job, &Job::finished, &loop, &QEventLoop::quit);
    job.start();
    loop.exec();
    const double seconds = timer.nsecsElapsed() / 1e9;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("%.3f %d %.0f\n", seconds, store.frameCount(), usage.ru_maxrss / 1024.0);
    return job.hasFailed() ? 1 : 0;
}
} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    const QStringList args = app.arguments();
    const auto value = [&](const QString &name, int fallback) {
        const qsizetype i = args.indexOf(name);
        return i > 0 && i + 1 < args.size() ? args[i + 1].toInt() : fallback;
    };
    const int threads = value("--threads", 2);
    if (const qsizetype i = args.indexOf("--case"); i > 0 && i + 2 < args.size())
        return runCase(args[i + 1], args[i + 2], threads);
    const int frames = value("--frames", 2000);
    QTemporaryDir dir;
    QElapsedTimer timer;
    timer.start();
    writeInputs(dir.path(), frames);
    std::printf("%d frames of 1280x720 written in %.0f s (raw bag %.0f MB, JPEG bag %.0f MB)\n",
                frames, timer.nsecsElapsed() / 1e9,
                QFileInfo(dir.filePath("raw.mcap")).size() / 1e6,
                QFileInfo(dir.filePath("jpeg.mcap")).size() / 1e6);
    struct Case {
        const char *name;
        const char *input;
    };
    QHash<QString, QStringList> results;
    for (const Case &c : {Case{"PNG folder", "png"}, Case{"raw rgb8 bag", "raw.mcap"},
                          Case{"JPEG folder", "jpeg"}, Case{"JPEG bag", "jpeg.mcap"}}) {
        QProcess child;
        child.start(app.applicationFilePath(),
                    {"--case", dir.filePath(c.input), dir.filePath(QString(c.input) + ".mlproj"),
                     "--threads", QString::number(threads)});
        child.waitForFinished(-1);
        const QStringList fields = QString::fromLatin1(child.readAllStandardOutput()).split(u' ');
        results.insert(c.name, fields);
        std::printf("%-13s %7.1f s  %5.1f frames/s  %s frames  peak %s MB\n", c.name,
                    fields.value(0).toDouble(),
                    fields.value(1).toDouble() / std::max(1e-9, fields.value(0).toDouble()),
                    qPrintable(fields.value(1)), qPrintable(fields.value(2).trimmed()));
    }
    const auto fps = [&](const char *name) {
        const QStringList r = results.value(name);
        return r.value(1).toDouble() / std::max(1e-9, r.value(0).toDouble());
    };
    const auto ratio = [&](const char *folder, const char *bag) { return fps(bag) / fps(folder); };
    std::printf("bag speed / folder speed: raw %.2f, JPEG %.2f\n",
                ratio("PNG folder", "raw rgb8 bag"), ratio("JPEG folder", "JPEG bag"));
    return 0;
}
