#include "media/importer.h"
#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/videoio.hpp>

using namespace markerlabel;

namespace {
QStringList names(const ImportResult &r)
{
    QStringList n;
    for (const NewFrame &f : r.frames)
        n << f.displayName;
    return n;
}
} // namespace

class TestImporter : public QObject
{
    Q_OBJECT
private slots:
    void folderIsWalkedRecursivelyInNaturalOrder()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("run/b"));
        QDir().mkpath(dir.filePath("run/a10"));
        QDir().mkpath(dir.filePath("run/a9"));
        const QByteArray png = test::encode(cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(0)), ".png");
        for (const char *name :
             {"run/img10.png", "run/img2.png", "run/b/x.JPG", "run/a10/1.png", "run/a9/1.png"})
            test::writeBytes(dir.filePath(name), png);
        test::writeBytes(dir.filePath("run/notes.txt"), "not an image");
        const ImportResult r = Importer({}).collect({dir.filePath("run")});
        QCOMPARE(names(r),
                 (QStringList{"a9/1.png", "a10/1.png", "b/x.JPG", "img2.png", "img10.png"}));
        QCOMPARE(r.skippedFiles, 1);
        QVERIFY(r.problems.isEmpty());
        // A numbered series shares a group key; the number is the order within it.
        QCOMPARE(r.frames[3].groupKey, r.frames[4].groupKey);
        QCOMPARE(r.frames[4].groupOrder, 10);
    }

    void badInputsAreNamedAndTheRestGoesOn()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("in/loop"));
        test::writeBytes(dir.filePath("in/good.png"),
                         test::encode(cv::Mat(8, 8, CV_8UC1, cv::Scalar(1)), ".png"));
        QVERIFY(QFile::link(dir.filePath("in"), dir.filePath("in/loop/back"))); // a symlink loop
        QVERIFY(QFile::link(dir.filePath("gone.png"), dir.filePath("in/dangling.png")));
        test::writeBytes(dir.filePath("doc.pdf"), "%PDF");
        const ImportResult r = Importer({}).collect(
            {dir.filePath("in"), dir.filePath("missing.jpg"), dir.filePath("doc.pdf")});
        QCOMPARE(names(r), QStringList{"good.png"});
        QStringList problemFiles;
        for (const ImportProblem &p : r.problems) {
            QVERIFY(!p.message.isEmpty());
            problemFiles << QFileInfo(p.file).fileName();
        }
        QVERIFY(problemFiles.contains("dangling.png"));
        QVERIFY(problemFiles.contains("missing.jpg"));
        QVERIFY(problemFiles.contains("doc.pdf"));
    }

    void projectFramesFolderIsSkipped()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("p.mlproj.frames/v.avi"));
        const QByteArray png = test::encode(cv::Mat(8, 8, CV_8UC1, cv::Scalar(1)), ".png");
        test::writeBytes(dir.filePath("p.mlproj.frames/v.avi/frame_000000.jpg"), png);
        test::writeBytes(dir.filePath("a.png"), png);
        ImportOptions options;
        options.skipDir = dir.filePath("p.mlproj.frames");
        QCOMPARE(names(Importer(options).collect({dir.path()})), QStringList{"a.png"});
    }

    void videoFramesAreExtracted_data()
    {
        QTest::addColumn<int>("every");
        QTest::addColumn<int>("expected");
        QTest::newRow("all") << 1 << 10;
        QTest::newRow("every 3rd") << 3 << 4;
    }
    void videoFramesAreExtracted()
    {
        QFETCH(int, every);
        QFETCH(int, expected);
        QTemporaryDir dir;
        const QString video = dir.filePath("robot run.avi");
        {
            cv::VideoWriter writer(video.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                                   10, cv::Size(160, 120));
            QVERIFY(writer.isOpened());
            for (int i = 0; i < 10; ++i)
                writer.write(cv::Mat(120, 160, CV_8UC3, cv::Scalar(i * 20, 100, 50)));
        }
        ImportOptions options;
        options.every = every;
        options.framesDir = dir.filePath("frames");
        int progressCalls = 0;
        const ImportResult r = Importer(options).collect({video}, [&](int, int, const QString &) {
            ++progressCalls;
            return true;
        });
        QVERIFY(r.problems.isEmpty());
        QCOMPARE(r.frames.size(), expected);
        QVERIFY(progressCalls > 0);
        QCOMPARE(r.frames[1].groupOrder, every);
        QCOMPARE(r.frames[1].displayName,
                 QStringLiteral("robot run.avi/frame_%1.jpg").arg(every, 6, 10, QChar('0')));
        for (const NewFrame &f : r.frames)
            QVERIFY(QFile::exists(f.absolutePath));
        // A second import reuses the extracted files.
        QCOMPARE(Importer(options).collect({video}).frames.size(), expected);
    }

    // n shards together import every input exactly once, in contiguous slices; a video is never
    // split (each shard would otherwise decode all of it).
    void shardsPartitionTheInputs_data()
    {
        QTest::addColumn<int>("count");
        QTest::newRow("1") << 1;
        QTest::newRow("3") << 3;
        QTest::newRow("more shards than inputs") << 9;
    }
    void shardsPartitionTheInputs()
    {
        QFETCH(int, count);
        QTemporaryDir dir;
        const QByteArray png = test::encode(cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(0)), ".png");
        QVERIFY(QDir().mkpath(dir.filePath("run")));
        for (int i = 1; i <= 5; ++i)
            test::writeBytes(dir.filePath(QStringLiteral("run/img%1.png").arg(i)), png);
        const QString video = dir.filePath("clip.avi");
        {
            cv::VideoWriter writer(video.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                                   10, cv::Size(64, 48));
            QVERIFY(writer.isOpened());
            for (int i = 0; i < 4; ++i)
                writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 90, 30)));
        }
        ImportOptions options;
        options.framesDir = dir.filePath("frames");
        const QStringList all = names(Importer(options).collect({dir.filePath("run"), video}));
        QCOMPARE(all.size(), 9);
        QStringList joined;
        int shardsWithVideo = 0;
        for (int i = 1; i <= count; ++i) {
            options.shardIndex = i;
            options.shardCount = count;
            const QStringList part = names(Importer(options).collect({dir.filePath("run"), video}));
            shardsWithVideo += part.filter("clip.avi").isEmpty() ? 0 : 1;
            if (part.filter("clip.avi").size() > 0)
                QCOMPARE(part.filter("clip.avi").size(), 4);
            joined += part;
        }
        QCOMPARE(joined, all);
        QCOMPARE(shardsWithVideo, 1);
    }

    void shardSpecIsParsed_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<int>("index");
        QTest::addColumn<int>("count");
        QTest::newRow("first") << "1/4" << 1 << 4;
        QTest::newRow("last") << "4/4" << 4 << 4;
        QTest::newRow("zero-based is refused") << "0/4" << 0 << 0;
        QTest::newRow("past the end") << "5/4" << 0 << 0;
        QTest::newRow("no count") << "3" << 0 << 0;
        QTest::newRow("garbage") << "a/b" << 0 << 0;
        QTest::newRow("negative") << "-1/2" << 0 << 0;
    }
    void shardSpecIsParsed()
    {
        QFETCH(QString, text);
        QFETCH(int, index);
        QFETCH(int, count);
        QString error;
        const std::optional<Shard> shard = parseShard(text, &error);
        QCOMPARE(shard.has_value(), index > 0);
        if (shard) {
            QCOMPARE(shard->index, index);
            QCOMPARE(shard->count, count);
        } else {
            QVERIFY(error.contains(text));
        }
    }

    void brokenVideoIsReported()
    {
        QTemporaryDir dir;
        test::writeBytes(dir.filePath("broken.mp4"), QByteArray("not a video").repeated(100));
        ImportOptions options;
        options.framesDir = dir.filePath("frames");
        const ImportResult r = Importer(options).collect({dir.filePath("broken.mp4")});
        QVERIFY(r.frames.isEmpty());
        QCOMPARE(r.problems.size(), 1);
        QVERIFY(r.problems[0].file.endsWith("broken.mp4"));
    }
};

QTEST_GUILESS_MAIN(TestImporter)
#include "tst_importer.moc"
