// Hostile and unusual inputs through the real CLI: each promise attacked from the side an outside
// attack found open. The same bag under other spellings and as a copy, a re-recording under the
// same name, repeated record times, an image overwritten after annotation, names that are not
// UTF-8, a merged part that points outside its tree, FIFOs where files belong, header and
// decompression bombs, a bag name at the file-name limit, an import whose images are all refused.
#include "bagwriter.h"
#include "testsupport.h"

#include "files/contenthash.h"
#include "project/projectstore.h"

#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QScopeGuard>
#include <QSet>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fcntl.h>
#include <sys/stat.h>

using namespace markerlabel;

namespace {
constexpr qint64 kStart = 1'700'000'000'000'000'000LL;
constexpr qint64 kStep = 100'000'000; // 10 frames a second

// A camera frame: markers 101 and 102 at a place that moves with `i`, and noise of `seed`, so no
// two frames (of any recording) share their bytes.
QByteArray cameraFrame(int i, int seed, const char *extension = ".jpg")
{
    cv::Mat image = test::imageWithMarker(101, 90, 60 + 7 * (i % 20), 80, 640, 360);
    test::imageWithMarker(102, 90, 380, 150 + 3 * (i % 20), 640, 360)(cv::Rect(330, 100, 300, 250))
        .copyTo(image(cv::Rect(330, 100, 300, 250)));
    cv::Mat noise(image.size(), CV_8U);
    cv::RNG rng(uint64(seed * 1000 + i));
    rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
    image += noise;
    return test::encode(image, extension);
}

QList<test::BagMessage>
recording(const QList<qint64> &times, int seed,
          const QString &topic = QStringLiteral("/camera/image_raw/compressed"))
{
    QList<test::BagMessage> messages;
    for (int i = 0; i < times.size(); ++i)
        messages.append({topic, QStringLiteral("sensor_msgs/msg/CompressedImage"), times[i],
                         test::cdrCompressedImage(times[i], cameraFrame(i, seed))});
    return messages;
}

QSet<QByteArray> hashesOf(const QList<test::BagMessage> &messages)
{
    QSet<QByteArray> hashes;
    for (const test::BagMessage &m : messages)
        hashes.insert(contentHash(m.data.mid(m.data.indexOf("\xff\xd8\xff"))));
    return hashes;
}

// A project's frames read with plain SQL (any schema version: the same checks run against
// projects older builds wrote).
struct StoredFrames {
    QStringList paths;        // absolute
    QList<QByteArray> hashes; // of each frame's file as it is now
    qsizetype size() const { return paths.size(); }
    QSet<QByteArray> distinct() const { return {hashes.cbegin(), hashes.cend()}; }
};

StoredFrames storedFrames(const QString &project)
{
    StoredFrames stored;
    if (!QFileInfo::exists(project))
        return stored;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "frames-of");
        db.setDatabaseName(project);
        db.setConnectOptions("QSQLITE_OPEN_READONLY");
        QSqlQuery q(db);
        if (db.open() && q.exec("SELECT path FROM frames ORDER BY id"))
            while (q.next()) {
                const QString path = QDir::cleanPath(
                    QFileInfo(project).absoluteDir().absoluteFilePath(q.value(0).toString()));
                QString ignored;
                stored.paths << path;
                stored.hashes << fileContentHash(path, &ignored).value_or("gone");
            }
    }
    QSqlDatabase::removeDatabase("frames-of");
    return stored;
}

// Runs a command line through the shell, for arguments Qt cannot pass (bytes that are not UTF-8).
test::CliRun shell(const QString &command, const QString &dir)
{
    QProcess p;
    p.setWorkingDirectory(dir);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("CLI"), QStringLiteral(MARKERLABEL_CLI));
    p.setProcessEnvironment(env);
    p.start(QStringLiteral("/bin/sh"), {QStringLiteral("-c"), command});
    if (!p.waitForFinished(120000)) {
        p.kill();
        p.waitForFinished();
        return {-2, {}, QStringLiteral("timed out")};
    }
    return {p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

} // namespace

class TestHostileInputs : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    int m_n = 0;

    QString fresh(const QString &name)
    {
        const QString path = m_dir.filePath(QStringLiteral("%1-%2").arg(m_n++).arg(name));
        QDir().mkpath(path);
        return path;
    }

private slots:
    void initTestCase() { QVERIFY(m_dir.isValid()); }

    // One source, however it is named: the folder, with a slash, through "./" and a link, and a
    // copy elsewhere add its 12 frames (two cameras) once, and the export keeps each camera's
    // pass in one split.
    void aBagUnderEverySpellingIsOneSource()
    {
        const QString dir = fresh("spellings");
        QList<qint64> times;
        for (int i = 0; i < 6; ++i)
            times << kStart + i * kStep;
        const QList<test::BagMessage> messages =
            recording(times, 1, "/left/compressed") + recording(times, 11, "/right/compressed");
        const QString bag = dir + "/bag";
        test::writeRosbag2Folder(bag, "bag_0.mcap",
                                 test::mcapFile(messages, test::McapChunks::Zstd));
        QVERIFY(QFile::link(bag, dir + "/link"));
        QDir().mkpath(dir + "/elsewhere/copy");
        for (const QString &f : {QStringLiteral("bag_0.mcap"), QStringLiteral("metadata.yaml")})
            QVERIFY(QFile::copy(bag + u'/' + f, dir + "/elsewhere/copy/" + f));
        const QString project = dir + "/p.mlproj";
        for (const QString &spelling : {bag, bag + "/", dir + "/./bag", dir + "/link",
                                        dir + "/elsewhere/copy", dir + "/elsewhere/copy/"}) {
            const test::CliRun run = test::runCli({"annotate", spelling, "--project", project});
            QVERIFY2(run.code == 0, qPrintable(spelling + ": " + run.err));
            const StoredFrames stored = storedFrames(project);
            QCOMPARE(stored.size(), messages.size());
            QCOMPARE(stored.distinct(), hashesOf(messages));
        }
        // No frames folder named after an empty name.
        for (const QString &entry :
             QDir(project + ".frames").entryList(QDir::Dirs | QDir::NoDotAndDotDot))
            QVERIFY2(!entry.startsWith(u'-'), qPrintable(entry));
        const test::CliRun exported =
            test::runCli({"export", "--project", project, "--out", dir + "/ds", "--include", "all",
                          "--split", "0.5,0.5,0"});
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
        QHash<QByteArray, QString> splitOf;
        QDirIterator it(dir + "/ds/images", QDir::Files, QDirIterator::Subdirectories);
        int images = 0;
        while (it.hasNext()) {
            const QString file = it.next();
            QString ignored;
            const QByteArray hash = fileContentHash(file, &ignored).value_or("");
            const QString split = QFileInfo(file).dir().dirName();
            QVERIFY2(!splitOf.contains(hash) || splitOf.value(hash) == split, qPrintable(file));
            splitOf.insert(hash, split);
            ++images;
        }
        QCOMPARE(images, int(messages.size()));
        // Each camera's pass lies in one split.
        for (const QString &camera : {QStringLiteral("/left/"), QStringLiteral("/right/")}) {
            QSet<QString> ofCamera;
            for (const test::BagMessage &m : messages)
                if (m.topic.startsWith(camera))
                    ofCamera.insert(
                        splitOf.value(contentHash(m.data.mid(m.data.indexOf("\xff\xd8\xff")))));
            QCOMPARE(ofCamera.size(), 1);
        }
    }

    // A new recording saved under the old name (same sim-time stamps) is another source: its
    // frames are imported beside the first recording's, none taken for the other's.
    void aReRecordingUnderTheSameNameIsImported()
    {
        const QString dir = fresh("rerecording");
        const QList<qint64> times{kStart, kStart + kStep, kStart + 2 * kStep};
        const QList<test::BagMessage> first = recording(times, 1), second = recording(times, 2);
        const QString bag = dir + "/run.mcap", project = dir + "/p.mlproj";
        test::writeBytes(bag, test::mcapFile(first));
        QCOMPARE(test::runCli({"annotate", bag, "--project", project}).code, 0);
        test::writeBytes(bag, test::mcapFile(second));
        const test::CliRun run = test::runCli({"annotate", bag, "--project", project});
        QVERIFY2(run.code == 0, qPrintable(run.err));
        const StoredFrames stored = storedFrames(project);
        QCOMPARE(stored.size(), first.size() + second.size());
        QCOMPARE(stored.distinct(), hashesOf(first) + hashesOf(second));
        // Each recording is its own group of frames: sequences never interleave the two.
        {
            QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "groups");
            db.setDatabaseName(project);
            QVERIFY(db.open());
            QSqlQuery q(db);
            QVERIFY(q.exec("SELECT count(DISTINCT group_key) FROM frames") && q.next());
            QCOMPARE(q.value(0).toInt(), 2);
        }
        QSqlDatabase::removeDatabase("groups");
    }

    // Record times that repeat out of order (a sim-time reset) lose no frame, and a re-run adds
    // none; a frame file someone replaced is not taken for the frame.
    void repeatedRecordTimesLoseNothing()
    {
        const QString dir = fresh("times");
        const qint64 t0 = kStart, t1 = kStart + kStep, t2 = kStart + 2 * kStep;
        const QList<test::BagMessage> messages = recording({t0, t1, t0, t2, t1}, 3);
        const QString bag = dir + "/sim.mcap", project = dir + "/p.mlproj";
        test::writeBytes(bag, test::mcapFile(messages, test::McapChunks::Plain));
        for (int run = 0; run < 2; ++run) {
            const test::CliRun r = test::runCli({"annotate", bag, "--project", project});
            QVERIFY2(r.code == 0, qPrintable(r.err));
            const StoredFrames stored = storedFrames(project);
            QCOMPARE(stored.size(), 5);
            QCOMPARE(stored.distinct(), hashesOf(messages));
        }
        // Someone put another image where a frame was written: the next import writes the
        // message's own frame beside it.
        const QString victim = storedFrames(project).paths.first();
        test::writeBytes(victim, cameraFrame(0, 99));
        QCOMPARE(test::runCli({"annotate", bag, "--project", project}).code, 0);
        const StoredFrames after = storedFrames(project);
        QVERIFY(after.distinct().contains(hashesOf(messages)));
    }

    // An image overwritten after annotation by another of the same size is left out of the export
    // by name; annotating again labels it anew; a reviewed one goes back to review.
    void anOverwrittenImageIsLeftOutByName()
    {
        const QString dir = fresh("overwritten");
        QDir().mkpath(dir + "/in");
        QDir().mkpath(dir + "/in/other");
        const int ids[3][2] = {{101, 102}, {111, 112}, {121, 122}};
        auto image = [](int a, int b) {
            cv::Mat m = test::imageWithMarker(a, 100, 60, 60, 640, 360);
            test::imageWithMarker(b, 100, 400, 150, 640, 360)(cv::Rect(340, 100, 280, 240))
                .copyTo(m(cv::Rect(340, 100, 280, 240)));
            return test::encode(m, ".bmp"); // same size for the same pixels: the size tells nothing
        };
        for (int i = 0; i < 3; ++i) {
            test::writeBytes(
                QStringLiteral("%1/in/IMG_%2.bmp").arg(dir).arg(i + 1, 4, 10, QChar('0')),
                image(ids[i][0], ids[i][1]));
            // Another camera's frames, so that the export has a validation split.
            test::writeBytes(QStringLiteral("%1/in/other/cam_%2.bmp").arg(dir).arg(i),
                             image(ids[i][1], ids[i][0]));
        }
        const QString project = dir + "/p.mlproj";
        QCOMPARE(test::runCli({"annotate", dir + "/in", "--project", project}).code, 0);
        const QString third = dir + "/in/IMG_0003.bmp";
        const QByteArray replacement = image(141, 142);
        QCOMPARE(replacement.size(), QFileInfo(third).size());
        test::writeBytes(third, replacement);
        const QStringList exportArgs{"export", "--project", project,     "--include",
                                     "all",    "--split",   "0.5,0.5,0", "--out"};
        const test::CliRun out = test::runCli(exportArgs + QStringList{dir + "/ds1"});
        QCOMPARE(out.code, 1);
        QVERIFY2(out.err.contains("IMG_0003.bmp") &&
                     out.err.contains("changed since it was annotated"),
                 qPrintable(out.err));
        QDirIterator labels(dir + "/ds1/labels", QDir::Files, QDirIterator::Subdirectories);
        int labelFiles = 0;
        for (; labels.hasNext(); ++labelFiles)
            QVERIFY(!labels.next().contains("IMG_0003"));
        QCOMPARE(labelFiles, 5);
        // Annotated again, it carries the new image's markers and is exported.
        QCOMPARE(test::runCli({"annotate", "--project", project}).code, 0);
        const test::CliRun again = test::runCli(exportArgs + QStringList{dir + "/ds2"});
        QVERIFY2(again.code == 0, qPrintable(again.err));
        ProjectStore store;
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QList<int> markers;
        qint64 thirdId = 0;
        for (const Frame &f : store.frames())
            if (f.displayName == QLatin1String("IMG_0003.bmp")) {
                thirdId = f.id;
                for (const Label &l : store.labels(f.id))
                    markers << l.markerId;
            }
        std::sort(markers.begin(), markers.end());
        QCOMPARE(markers, (QList<int>{141, 142}));
        // Reviewed, then changed: annotate puts it back in the queue, flagged, its review undone.
        QVERIFY(store.setReviewState(thirdId, ReviewState::Reviewed));
        store.close();
        test::writeBytes(third, image(131, 132));
        const test::CliRun rerun = test::runCli({"annotate", "--project", project});
        QVERIFY2(rerun.out.contains("back in review"), qPrintable(rerun.out));
        QVERIFY(store.open(project, ProjectStore::OpenMode::ReadOnly, nullptr));
        const std::optional<Frame> changed = store.frame(thirdId);
        QCOMPARE(changed->reviewState, ReviewState::Unreviewed);
        QVERIFY(changed->flags.contains(QLatin1String(flag::ImageChanged)));
        QVERIFY(changed->flags.contains(QLatin1String(flag::NeedsReview)));
    }

    // File names that are not UTF-8 are named with their reason, in a folder and given directly.
    void namesThatAreNotUtf8AreNamed()
    {
        const QString dir = fresh("latin1");
        QDir().mkpath(dir + "/in");
        test::writeBytes(dir + "/in/ok.jpg", cameraFrame(0, 4));
        const test::CliRun folder = shell(
            "cp in/ok.jpg \"in/$(printf '\\334bung.jpg')\" && $CLI annotate in --project p.mlproj",
            dir);
        QCOMPARE(folder.code, 1);
        QVERIFY2(folder.err.contains("\\xdcbung.jpg") && folder.err.contains("not valid UTF-8"),
                 qPrintable(folder.err));
        QVERIFY2(folder.out.contains("annotated 1 frames"), qPrintable(folder.out));
        const test::CliRun direct =
            shell("$CLI annotate \"in/$(printf '\\334bung.jpg')\" --project q.mlproj", dir);
        QCOMPARE(direct.code, 1);
        QVERIFY2(direct.err.contains("not valid UTF-8"), qPrintable(direct.err));
    }

    // A merged part whose frames lie outside its own tree, or have no size, is refused whole;
    // nothing foreign reaches an export.
    void mergeRefusesAPartThatLeavesItsTree_data()
    {
        QTest::addColumn<QString>("damage");
        QTest::addColumn<QString>("said");
        QTest::newRow("path outside")
            << "UPDATE frames SET path = '../private-elsewhere/secret.png'"
               " WHERE id = (SELECT min(id) FROM frames)"
            << "outside the part's own inputs";
        QTest::newRow("path to /etc") << "UPDATE frames SET path = '../../../../../../etc/passwd'"
                                         " WHERE id = (SELECT min(id) FROM frames)"
                                      << "outside the part's own inputs";
        QTest::newRow("no size") << "UPDATE frames SET width = -1, height = 0"
                                    " WHERE id = (SELECT min(id) FROM frames)"
                                 << "has no size";
        // With a forged source beside it, the path is inside; what it lacks is the record of its
        // image's content, without which no export could tell the image from its label's.
        QTest::newRow("forged source, no identity")
            << "INSERT INTO sources(kind, path) VALUES('folder', '../private-elsewhere');"
               " UPDATE frames SET path = '../private-elsewhere/secret.png', file_size = -1"
               " WHERE id = (SELECT min(id) FROM frames)"
            << "no record of its image's content";
    }
    void mergeRefusesAPartThatLeavesItsTree()
    {
        QFETCH(QString, damage);
        QFETCH(QString, said);
        const QString dir = fresh("merge");
        QDir().mkpath(dir + "/shards/in");
        QDir().mkpath(dir + "/private-elsewhere");
        for (int i = 0; i < 3; ++i)
            test::writeBytes(QStringLiteral("%1/shards/in/f%2.jpg").arg(dir).arg(i),
                             cameraFrame(i, 5));
        test::writeBytes(dir + "/private-elsewhere/secret.png", cameraFrame(9, 5, ".png"));
        const QString part = dir + "/shards/part.mlproj";
        QCOMPARE(test::runCli({"annotate", dir + "/shards/in", "--project", part}).code, 0);
        {
            QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "damage");
            db.setDatabaseName(part);
            QVERIFY(db.open());
            QSqlQuery q(db);
            for (const QString &statement : damage.split(u';'))
                QVERIFY2(q.exec(statement), qPrintable(q.lastError().text()));
            db.close();
        }
        QSqlDatabase::removeDatabase("damage");
        const QString project = dir + "/main.mlproj";
        const test::CliRun merged = test::runCli({"merge", part, "--project", project});
        QCOMPARE(merged.code, 1);
        QVERIFY2(merged.err.contains(part) && merged.err.contains(said), qPrintable(merged.err));
        QCOMPARE(storedFrames(project).size(), 0);
    }

    // A FIFO where a bag's storage file or metadata.yaml belongs is refused at once, named.
    void fifosAreRefusedNotWaitedOn_data()
    {
        QTest::addColumn<QString>("fifo");
        QTest::addColumn<QString>("command");
        for (const char *command : {"annotate", "bag-info"}) {
            QTest::addRow("storage file, %s", command) << "bag_0.mcap" << command;
            QTest::addRow("metadata.yaml, %s", command) << "metadata.yaml" << command;
        }
    }
    void fifosAreRefusedNotWaitedOn()
    {
        QFETCH(QString, fifo);
        QFETCH(QString, command);
        const QString dir = fresh("fifo");
        test::writeRosbag2Folder(dir + "/bag", "bag_0.mcap",
                                 test::mcapFile(recording({kStart}, 6)));
        QFile::remove(dir + "/bag/" + fifo);
        QCOMPARE(::mkfifo(QFile::encodeName(dir + "/bag/" + fifo).constData(), 0600), 0);
        const QStringList args =
            command == u"annotate"
                ? QStringList{"annotate", dir + "/bag", "--project", dir + "/p.mlproj"}
                : QStringList{"bag-info", dir + "/bag"};
        const test::CliRun run = test::runCli(args, 60000);
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains(fifo) && run.err.contains("FIFO"), qPrintable(run.err));
    }

    // Images that only claim a huge size are refused from their headers, by name: a JPEG in a
    // bag (bag-info and import), raw Bayer frames of 16000x16000, a TIFF in a folder.
    void sizeBombsAreRefusedByTheirHeaders()
    {
        const QString dir = fresh("bombs");
        const QList<test::BagMessage> messages{
            {"/camera/compressed", "sensor_msgs/msg/CompressedImage", kStart,
             test::cdrCompressedImage(kStart, test::imageClaiming(".jpg", 30000, 30000))},
            {"/camera/bayer", "sensor_msgs/msg/Image", kStart,
             test::cdrRawImage(kStart, 16000, 16000, "bayer_rggb8", 16000, QByteArray(64, '\0'))}};
        const QString bag = dir + "/bombs.mcap";
        test::writeBytes(bag, test::mcapFile(messages, test::McapChunks::Zstd));
        const test::CliRun info = test::runCli({"bag-info", bag});
        QVERIFY2(info.out.contains("30000") || info.err.contains("30000"),
                 qPrintable(info.out + info.err));
        const test::CliRun imported =
            test::runCli({"annotate", bag, "--project", dir + "/p.mlproj"});
        QCOMPARE(imported.code, 1);
        QVERIFY2(imported.err.contains("/camera/compressed") &&
                     imported.err.contains("over the 100 MP limit"),
                 qPrintable(imported.err));
        QVERIFY2(imported.err.contains("/camera/bayer") && imported.err.contains("16000x16000"),
                 qPrintable(imported.err));
        QDir().mkpath(dir + "/in");
        test::writeBytes(dir + "/in/huge.tif", test::imageClaiming(".tif", 30000, 30000));
        const test::CliRun tiff =
            test::runCli({"annotate", dir + "/in", "--project", dir + "/q.mlproj"});
        QCOMPARE(tiff.code, 1);
        QVERIFY2(tiff.err.contains("huge.tif") && tiff.err.contains("over the 100 MP limit"),
                 qPrintable(tiff.err));
    }

    // rosbag2 file compression that unpacks 30000:1 is refused as a bomb before it fills the
    // disk, and leaves nothing in the temporary folder, killed or not.
    void aFileCompressionBombIsRefusedAndLeavesNothing()
    {
        const QString dir = fresh("zbomb");
        const QByteArray packed = test::zstdOfZeros(400LL << 20); // 400 MB in a few kB
        QVERIFY(packed.size() < 100'000);
        test::writeRosbag2Folder(dir + "/bag", "bag_0.mcap.zstd", packed, "file");
        const QString tmp = dir + "/tmp";
        QDir().mkpath(tmp);
        QProcess p;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert("TMPDIR", tmp);
        // Qt's runtime folder (0700, or Qt makes one in TMPDIR) elsewhere: tmp holds only ours.
        const QString runtime = dir + "/runtime";
        QDir().mkpath(runtime);
        QFile::setPermissions(runtime, QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                           QFileDevice::ExeOwner);
        env.insert("XDG_RUNTIME_DIR", runtime);
        p.setProcessEnvironment(env);
        p.start(MARKERLABEL_CLI, {"annotate", dir + "/bag", "--project", dir + "/p.mlproj"});
        QVERIFY(p.waitForFinished(120000));
        QCOMPARE(p.exitCode(), 1);
        const QString err = QString::fromUtf8(p.readAllStandardError());
        QVERIFY2(err.contains("bag_0.mcap.zstd") && err.contains("decompression bomb"),
                 qPrintable(err));
        QCOMPARE(QDir(tmp).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden),
                 QStringList());
        // Killed while it unpacks: the unpacked file never had a name.
        p.start(MARKERLABEL_CLI, {"bag-info", dir + "/bag"});
        QVERIFY(p.waitForStarted());
        QTest::qWait(150); // a moment inside the unpacking (the kill lands wherever it lands)
        p.kill();
        QVERIFY(p.waitForFinished());
        QCOMPARE(QDir(tmp).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden),
                 QStringList());
    }

    // A bag name at the file-name limit still gets a frames folder that fits.
    void aLongBagNameFitsItsFramesFolder()
    {
        const QString dir = fresh("long");
        const QString name = QString(246, u'b') + ".mcap"; // 251 bytes: a legal name
        test::writeBytes(dir + u'/' + name, test::mcapFile(recording({kStart, kStart + kStep}, 7)));
        const test::CliRun run =
            test::runCli({"annotate", dir + u'/' + name, "--project", dir + "/p.mlproj"});
        QVERIFY2(run.code == 0, qPrintable(run.err));
        QCOMPARE(storedFrames(dir + "/p.mlproj").size(), 2);
    }

    // Frames written onto a full disk say so, with the frame's path; nothing half-written stays.
    void aFullDiskIsSaidInWords()
    {
        if (!test::runningAsRoot())
            QSKIP("mounting a small file system needs root");
        const QString dir = fresh("full");
        const QString small = dir + "/small";
        QDir().mkpath(small);
        if (QProcess::execute("mount", {"-t", "tmpfs", "-o", "size=3m", "tmpfs", small}) != 0)
            QSKIP("cannot mount a tmpfs here");
        auto unmount = qScopeGuard([&] { QProcess::execute("umount", {"-l", small}); });
        QList<test::BagMessage> messages;
        for (int i = 0; i < 6; ++i) { // noise compresses to nothing: about 1 MB a frame
            cv::Mat noise(720, 1280, CV_8UC3);
            cv::randu(noise, 0, 256);
            messages.append(
                {"/camera/compressed", "sensor_msgs/msg/CompressedImage", kStart + i * kStep,
                 test::cdrCompressedImage(kStart + i * kStep, test::encode(noise, ".jpg"))});
        }
        test::writeBytes(dir + "/big.mcap", test::mcapFile(messages));
        const test::CliRun run =
            test::runCli({"annotate", dir + "/big.mcap", "--project", small + "/p.mlproj"});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains("the disk is full") &&
                     run.err.contains(small + "/p.mlproj.frames/"),
                 qPrintable(run.err));
        QVERIFY2(!run.err.contains("Unknown error"), qPrintable(run.err));
        QDirIterator files(small, QDir::Files | QDir::Hidden, QDirIterator::Subdirectories);
        while (files.hasNext()) {
            const QString f = files.next();
            QVERIFY2(!QFileInfo(f).fileName().startsWith(u'.'), qPrintable(f)); // no temporary left
        }
    }

    // A video saved again under its name, the same in its first MiB and different after: its new
    // frames are imported, none taken for the old recording's files.
    void aVideoReRecordedUnderItsNameIsImported()
    {
        const QString dir = fresh("video");
        auto writeVideo = [&](const QString &file, int seed) {
            cv::VideoWriter writer(file.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                                   10, cv::Size(640, 360));
            QVERIFY(writer.isOpened());
            for (int i = 0; i < 40; ++i) { // strong noise: the first MiB holds a few frames
                cv::Mat frame(360, 640, CV_8UC3);
                cv::RNG rng(uint64(i < 30 ? i : seed * 100 + i));
                rng.fill(frame, cv::RNG::UNIFORM, 0, 256);
                writer.write(frame);
            }
        };
        writeVideo(dir + "/a.avi", 2);
        writeVideo(dir + "/b.avi", 3);
        // The headers before the frames give sizes; make B's those of A, so that the first MiB
        // is the same (the players read the frames by their index, at the end).
        QByteArray bytesA, bytesB;
        {
            QFile a(dir + "/a.avi"), b(dir + "/b.avi");
            QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
            bytesA = a.readAll();
            bytesB = b.readAll();
        }
        const qsizetype movi = bytesA.indexOf("movi") + 4;
        QCOMPARE(bytesB.indexOf("movi") + 4, movi);
        bytesB.replace(0, movi, bytesA.left(movi));
        test::writeBytes(dir + "/b.avi", bytesB);
        QCOMPARE(bytesA.left(1 << 20), bytesB.left(1 << 20));
        const QString video = dir + "/rec.avi", project = dir + "/p.mlproj";
        QVERIFY(QFile::copy(dir + "/a.avi", video));
        QCOMPARE(test::runCli({"annotate", video, "--project", project}).code, 0);
        QCOMPARE(storedFrames(project).size(), 40);
        QVERIFY(QFile::remove(video) && QFile::copy(dir + "/b.avi", video));
        const test::CliRun run = test::runCli({"annotate", video, "--project", project});
        QVERIFY2(run.code == 0, qPrintable(run.err));
        const StoredFrames stored = storedFrames(project);
        QCOMPARE(stored.size(), 50); // the 10 frames that differ, beside the first recording's
        QCOMPARE(stored.distinct().size(), 50);
    }

    // A bag still being recorded, imported again once it grew: only its new messages are added
    // (the earlier ones are found, byte for byte, where the first import put them).
    void aBagThatGrewAddsOnlyItsNewFrames()
    {
        const QString dir = fresh("grown");
        QList<qint64> times;
        for (int i = 0; i < 15; ++i)
            times << kStart + i * kStep;
        const QList<test::BagMessage> all = recording(times, 4);
        const QString bag = dir + "/live.mcap", project = dir + "/p.mlproj";
        test::writeBytes(bag, test::mcapFile(all.mid(0, 10)));
        QCOMPARE(test::runCli({"annotate", bag, "--project", project}).code, 0);
        test::writeBytes(bag, test::mcapFile(all));
        QCOMPARE(test::runCli({"annotate", bag, "--project", project}).code, 0);
        const StoredFrames stored = storedFrames(project);
        QCOMPARE(stored.size(), 15);
        QCOMPARE(stored.distinct(), hashesOf(all));
    }

    // A project made through a link to its folder is the same project under its real name: no
    // frame twice, none "gone".
    void aProjectThroughALinkedFolderIsOne()
    {
        const QString dir = fresh("linked");
        QDir().mkpath(dir + "/real/imgs");
        for (int i = 0; i < 4; ++i)
            test::writeBytes(QStringLiteral("%1/real/imgs/f%2.jpg").arg(dir).arg(i),
                             cameraFrame(i, 8));
        QVERIFY(QFile::link(dir + "/real", dir + "/link"));
        QCOMPARE(test::runCli({"annotate", dir + "/link/imgs", "--project", dir + "/link/p.mlproj"})
                     .code,
                 0);
        QCOMPARE(test::runCli({"annotate", dir + "/real/imgs", "--project", dir + "/real/p.mlproj"})
                     .code,
                 0);
        const StoredFrames stored = storedFrames(dir + "/real/p.mlproj");
        QCOMPARE(stored.size(), 4);
        QVERIFY(!stored.distinct().contains("gone"));
        // Moved with its folder, it still finds every image.
        QVERIFY(QDir().rename(dir + "/real", dir + "/moved"));
        QVERIFY(!storedFrames(dir + "/moved/p.mlproj").distinct().contains("gone"));
    }

    // metadata.yaml that lists one file twice, or a link that leaves the bag's folder, is refused.
    void aBagFolderListingAFileTwiceOrOutsideIsRefused_data()
    {
        QTest::addColumn<QString>("second");
        QTest::addColumn<QString>("said");
        QTest::newRow("twice") << "./x_0.mcap"
                               << "twice";
        QTest::newRow("a link out of the folder") << "outside.mcap"
                                                  << "outside the bag's folder";
    }
    void aBagFolderListingAFileTwiceOrOutsideIsRefused()
    {
        QFETCH(QString, second);
        QFETCH(QString, said);
        const QString dir = fresh("listed");
        test::writeRosbag2Folder(dir + "/bag", "x_0.mcap", test::mcapFile(recording({kStart}, 5)));
        test::writeBytes(dir + "/elsewhere.mcap", test::mcapFile(recording({kStart + kStep}, 6)));
        QVERIFY(QFile::link(dir + "/elsewhere.mcap", dir + "/bag/outside.mcap"));
        QByteArray yaml;
        QFile f(dir + "/bag/metadata.yaml");
        QVERIFY(f.open(QIODevice::ReadOnly));
        yaml = f.readAll().replace("    - x_0.mcap\n",
                                   "    - x_0.mcap\n    - " + second.toUtf8() + "\n");
        f.close();
        test::writeBytes(dir + "/bag/metadata.yaml", yaml);
        const test::CliRun run =
            test::runCli({"annotate", dir + "/bag", "--project", dir + "/p.mlproj"});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains(second) && run.err.contains(said), qPrintable(run.err));
        QCOMPARE(storedFrames(dir + "/p.mlproj").size(), 0);
    }

    // Parts made from copies of one folder and one bag merge into each image once.
    void mergedCopiesOfOneSourceAreOneSource()
    {
        const QString dir = fresh("mergecopies");
        QDir().mkpath(dir + "/a");
        for (int i = 0; i < 4; ++i)
            test::writeBytes(QStringLiteral("%1/a/f%2.jpg").arg(dir).arg(i), cameraFrame(i, 9));
        QDir().mkpath(dir + "/b");
        for (const QString &f : QDir(dir + "/a").entryList(QDir::Files))
            QVERIFY(QFile::copy(dir + "/a/" + f, dir + "/b/" + f));
        const QList<test::BagMessage> messages =
            recording({kStart, kStart + kStep, kStart + 2 * kStep}, 10);
        test::writeBytes(dir + "/run.mcap", test::mcapFile(messages));
        QVERIFY(QFile::copy(dir + "/run.mcap", dir + "/copy.mcap"));
        QCOMPARE(test::runCli(
                     {"annotate", dir + "/a", dir + "/run.mcap", "--project", dir + "/1.mlproj"})
                     .code,
                 0);
        QCOMPARE(test::runCli(
                     {"annotate", dir + "/b", dir + "/copy.mcap", "--project", dir + "/2.mlproj"})
                     .code,
                 0);
        const test::CliRun merged = test::runCli(
            {"merge", dir + "/1.mlproj", dir + "/2.mlproj", "--project", dir + "/all.mlproj"});
        QVERIFY2(merged.code == 0, qPrintable(merged.err));
        const StoredFrames stored = storedFrames(dir + "/all.mlproj");
        QCOMPARE(stored.size(), 4 + messages.size());
        QCOMPARE(stored.distinct().size(), 4 + messages.size());
    }

    // A replacement of other proportions with the stored size and time is caught by its header.
    void aReplacementOfOtherProportionsIsCaught()
    {
        const QString dir = fresh("transposed");
        QDir().mkpath(dir + "/in");
        auto bmp = [](int w, int h, int id) {
            return test::encode(test::imageWithMarker(id, 60, 20, 20, w, h), ".bmp");
        };
        QDir().mkpath(dir + "/in/other"); // another camera: the export has a validation split
        for (int i = 0; i < 3; ++i) {
            test::writeBytes(QStringLiteral("%1/in/f%2.bmp").arg(dir).arg(i),
                             bmp(320, 200, 101 + i));
            test::writeBytes(QStringLiteral("%1/in/other/g%2.bmp").arg(dir).arg(i),
                             bmp(320, 200, 111 + i));
        }
        const QString project = dir + "/p.mlproj";
        QCOMPARE(test::runCli({"annotate", dir + "/in", "--project", project}).code, 0);
        const QString victim = dir + "/in/f0.bmp";
        struct stat before {};
        QCOMPARE(::stat(QFile::encodeName(victim).constData(), &before), 0);
        const QByteArray other = bmp(200, 320, 104);
        QCOMPARE(other.size(), QFileInfo(victim).size());
        test::writeBytes(victim, other);
        // `touch -r`: the time as it was, to the nanosecond; only the header can tell now.
        const timespec times[2] = {before.st_atim, before.st_mtim};
        QCOMPARE(::utimensat(AT_FDCWD, QFile::encodeName(victim).constData(), times, 0), 0);
        const test::CliRun out = test::runCli({"export", "--project", project, "--include", "all",
                                               "--split", "0.5,0.5,0", "--out", dir + "/ds"});
        QCOMPARE(out.code, 1);
        QVERIFY2(out.err.contains("f0.bmp") && out.err.contains("200x320 now"),
                 qPrintable(out.err));
    }

    // A project name that leaves no room for the files SQLite keeps beside it is said in words.
    void aProjectNameTooLongForItsSideFilesIsSaid()
    {
        const QString dir = fresh("longproject");
        const QString project = dir + u'/' + QString(244, u'p') + ".mlproj"; // 251 bytes
        const test::CliRun run = test::runCli({"annotate", dir, "--project", project});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains("251 bytes") && run.err.contains("at most 247"),
                 qPrintable(run.err));
    }

    // A file name with a newline or a terminal escape is shown escaped: one message, one line.
    void controlCharactersInNamesStayOnTheirLine()
    {
        const QString dir = fresh("control");
        QDir().mkpath(dir + "/in");
        test::writeBytes(dir + "/in/bad\nname\x1b[31m.jpg", QByteArray());
        const test::CliRun run =
            test::runCli({"annotate", dir + "/in", "--project", dir + "/p.mlproj"});
        QCOMPARE(run.code, 1);
        const QStringList lines = run.err.split(u'\n').filter("name");
        QCOMPARE(lines.size(), 1);
        QVERIFY2(lines[0].contains("bad\\x0aname\\x1b[31m.jpg") && lines[0].contains("empty file"),
                 qPrintable(lines[0]));
    }

    // import-yolo: the same image in two splits (or already in the project) is one frame.
    void importYoloImportsTheSameImageOnce()
    {
        const QString dir = fresh("yolodup");
        for (const char *split : {"train", "val"}) {
            QDir().mkpath(dir + QStringLiteral("/ds/images/") + split);
            QDir().mkpath(dir + QStringLiteral("/ds/labels/") + split);
            test::writeBytes(dir + QStringLiteral("/ds/images/%1/a.jpg").arg(split),
                             cameraFrame(0, 12));
            test::writeBytes(dir + QStringLiteral("/ds/labels/%1/a.txt").arg(split),
                             "0 0.2 0.3 0.1 0.2\n");
        }
        test::writeBytes(dir + "/ds/labels/train/orphan.txt", "0 0.5 0.5 0.1 0.1\n");
        test::writeBytes(dir + "/ds/data.yaml",
                         "train: images/train\nval: images/val\nnames: {0: '101'}\n");
        const test::CliRun run =
            test::runCli({"import-yolo", dir + "/ds", "--project", dir + "/p.mlproj"});
        QVERIFY2(run.err.contains("the same image as"), qPrintable(run.err));
        QVERIFY2(run.err.contains("orphan.txt") && run.err.contains("without its image"),
                 qPrintable(run.err));
        QCOMPARE(storedFrames(dir + "/p.mlproj").size(), 1);
    }

    // import-yolo says what it imported: a dataset whose images are all refused imports no
    // backgrounds and does not claim it did.
    void importYoloCountsWhatItImported()
    {
        const QString dir = fresh("yolo");
        QDir().mkpath(dir + "/ds/images/train");
        test::writeBytes(dir + "/ds/data.yaml",
                         "train: images/train\nval: images/train\nnames: {0: '101'}\n");
        test::writeBytes(dir + "/ds/images/train/a.jpg", "not an image");
        test::writeBytes(dir + "/ds/images/train/b.jpg", QByteArray());
        const test::CliRun run =
            test::runCli({"import-yolo", dir + "/ds", "--project", dir + "/p.mlproj"});
        QVERIFY2(!run.out.contains("reviewed backgrounds") &&
                     !run.err.contains("reviewed backgrounds"),
                 qPrintable(run.out + run.err));
        QVERIFY2(run.err.contains("a.jpg") && run.err.contains("b.jpg"), qPrintable(run.err));
        QCOMPARE(storedFrames(dir + "/p.mlproj").size(), 0);
    }
};

QTEST_GUILESS_MAIN(TestHostileInputs)
#include "tst_hostileinputs.moc"
