// Hostile and unusual recordings through the real CLI, each promise attacked from the side an
// outside attack found open: the same bag under other spellings and as a copy, a re-recording
// under the same name, a bag that grew, repeated record times, a video re-recorded with the same
// first MiB, FIFOs where files belong, metadata that lists a file twice or leaves the folder,
// header, pixel and decompression bombs, a bag name at the file-name limit, a full disk.
#include "hostilefixture.h"

#include "project/projectstore.h"

#include <QDateTime>
#include <QDirIterator>
#include <QFile>
#include <QScopeGuard>
#include <QSqlError>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fcntl.h>
#include <sys/stat.h>

using namespace markerlabel;
using namespace markerlabel::test;

class TestHostileBags : public QObject, protected FreshFolders
{
    Q_OBJECT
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

    // One recording that reaches the project under several identities (a bag given twice in one
    // run, a split bag's folder and one of its files, a copy listing its files the other way
    // round) adds each of its messages once, and leaves no second copy of a frame behind.
    void oneRecordingUnderSeveralIdentitiesIsImportedOnce_data()
    {
        QTest::addColumn<QList<QStringList>>("runs"); // inputs of each annotate run, under dir
        QTest::newRow("a file and its copy in one run")
            << QList<QStringList>{{"split/bag_0.mcap", "copy.mcap"}};
        QTest::newRow("a split bag, then its second file")
            << QList<QStringList>{{"split"}, {"split/bag_1.mcap"}};
        QTest::newRow("a split bag's second file, then the bag")
            << QList<QStringList>{{"split/bag_1.mcap"}, {"split"}};
        QTest::newRow("a copy that lists its files the other way round")
            << QList<QStringList>{{"split"}, {"reversed"}};
        QTest::newRow("both orders in one run") << QList<QStringList>{{"split", "reversed"}};
        QTest::newRow("a copy with its topic renamed")
            << QList<QStringList>{{"split/bag_0.mcap"}, {"renamed.mcap"}};
    }
    void oneRecordingUnderSeveralIdentitiesIsImportedOnce()
    {
        QFETCH(QList<QStringList>, runs);
        const QString dir = fresh("identities");
        QList<qint64> times;
        for (int i = 0; i < 8; ++i)
            times << kStart + i * kStep;
        const QList<test::BagMessage> messages = recording(times, 3);
        const QByteArray first = test::mcapFile(messages.mid(0, 4), test::McapChunks::Zstd),
                         second = test::mcapFile(messages.mid(4), test::McapChunks::Zstd);
        auto writeSplit = [&](const QString &folder, const QStringList &order) {
            QDir().mkpath(folder);
            test::writeBytes(folder + "/bag_0.mcap", first);
            test::writeBytes(folder + "/bag_1.mcap", second);
            test::writeBytes(folder + "/metadata.yaml",
                             QStringLiteral("rosbag2_bagfile_information:\n  version: 5\n"
                                            "  storage_identifier: mcap\n"
                                            "  relative_file_paths:\n    - %1\n    - %2\n")
                                 .arg(order.value(0), order.value(1))
                                 .toUtf8());
        };
        writeSplit(dir + "/split", {"bag_0.mcap", "bag_1.mcap"});
        writeSplit(dir + "/reversed", {"bag_1.mcap", "bag_0.mcap"});
        test::writeBytes(dir + "/copy.mcap", first);
        QList<test::BagMessage> renamed = messages.mid(0, 4);
        for (test::BagMessage &m : renamed)
            m.topic = QStringLiteral("/renamed/compressed");
        test::writeBytes(dir + "/renamed.mcap", test::mcapFile(renamed, test::McapChunks::Zstd));
        const QString project = dir + "/p.mlproj";
        QSet<QByteArray> expected;
        for (const QStringList &inputs : runs) {
            QStringList args{"annotate"};
            for (const QString &input : inputs) {
                args << dir + u'/' + input;
                const bool whole = !input.endsWith(".mcap");
                for (const test::BagMessage &m : whole                       ? messages
                                                 : input.endsWith("_1.mcap") ? messages.mid(4)
                                                                             : messages.mid(0, 4))
                    expected.insert(contentHash(m.data.mid(m.data.indexOf("\xff\xd8\xff"))));
            }
            const test::CliRun run = test::runCli(args + QStringList{"--project", project});
            QVERIFY2(run.code == 0, qPrintable(run.err));
            const StoredFrames stored = storedFrames(project);
            QCOMPARE(stored.distinct(), expected);
            QCOMPARE(stored.size(), expected.size());
        }
        // Every frame file in the frames folder is a frame of the project.
        QCOMPARE(test::filesUnder(project + ".frames").size(), storedFrames(project).size());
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

    // A device, or a loop, behind a link is said by the name it was given, with where it leads.
    void aLinkIsNamedAsGiven()
    {
        const QString dir = fresh("links");
        QVERIFY(QFile::link("/dev/zero", dir + "/zero.mcap"));
        QVERIFY(QFile::link(dir + "/loop.jpg", dir + "/loop.jpg"));
        const test::CliRun run = test::runCli(
            {"annotate", dir + "/zero.mcap", dir + "/loop.jpg", "--project", dir + "/p.mlproj"});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains("zero.mcap (a link to /dev/zero)") && run.err.contains("device"),
                 qPrintable(run.err));
        QVERIFY2(run.err.contains("loop.jpg: symbolic link loop"), qPrintable(run.err));
    }

    // A frame file a killed run was writing (its temporary beside it) is cleared by the next run,
    // of a bag or of a video; other files in the folder stay.
    void aKilledWritersTemporaryIsClearedNextTime_data()
    {
        QTest::addColumn<QString>("input");
        QTest::newRow("bag") << "run.mcap";
        QTest::newRow("video") << "run.avi";
    }
    void aKilledWritersTemporaryIsClearedNextTime()
    {
        QFETCH(QString, input);
        const QString dir = fresh("temporaries");
        if (input.endsWith(".mcap")) {
            test::writeBytes(dir + "/run.mcap",
                             test::mcapFile(recording({kStart, kStart + kStep}, 8)));
        } else {
            cv::VideoWriter writer((dir + "/run.avi").toStdString(),
                                   cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                                   cv::Size(640, 360));
            QVERIFY(writer.isOpened());
            for (int i = 0; i < 2; ++i)
                writer.write(cv::imdecode(
                    cv::Mat(1, int(cameraFrame(i, 8).size()), CV_8U, cameraFrame(i, 8).data()),
                    cv::IMREAD_COLOR));
        }
        const QStringList args{"annotate", dir + u'/' + input, "--project", dir + "/p.mlproj"};
        QCOMPARE(test::runCli(args).code, 0);
        const StoredFrames stored = storedFrames(dir + "/p.mlproj");
        QCOMPARE(stored.size(), 2);
        const QString topicFolder = QFileInfo(stored.paths.first()).absolutePath();
        const QString temporary =
            topicFolder + "/." + QFileInfo(stored.paths.first()).fileName() + ".a1b2c3";
        test::writeBytes(temporary, "half a frame");
        test::writeBytes(topicFolder + "/.notes", "someone's");
        QCOMPARE(test::runCli(args).code, 0);
        QVERIFY(!QFileInfo::exists(temporary));
        QVERIFY(QFileInfo::exists(topicFolder + "/.notes"));
        QCOMPARE(storedFrames(dir + "/p.mlproj").size(), 2);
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
};

QTEST_GUILESS_MAIN(TestHostileBags)
#include "tst_hostilebags.moc"
