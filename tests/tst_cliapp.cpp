// markerlabel-cli end to end, as a user runs it: bags, annotate and its report, export and
// import-yolo, sweep and assist with the tiny model, kills and resumes, shards merged.
#include "cliappfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestCliApp : public QObject, protected CliAppFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    // bag-info lists what a user chooses --topic from; annotate reads bags among other inputs:
    // a damaged one is named with its position and exit code 1, the rest imported.
    void bagsFromTheCommandLine()
    {
        const QString bags = test::rosbagsDir();
        if (bags.isEmpty())
            QSKIP("../shared/rosbags is not beside this clone");
        const Run info = cli({"bag-info", bags + "/r2_mcap_multitopic_zstd"});
        QCOMPARE(info.code, 0);
        for (const char *part :
             {"rosbag2 MCAP", "/camera/left/image_raw", "sensor_msgs/msg/Image", "mono8",
              "6 messages", "320x240", "bgr8; png compressed bgr8", "not images: ", "/chatter"})
            QVERIFY2(info.out.contains(part), qPrintable(part + (": " + info.out)));
        QCOMPARE(cli({"bag-info", path("no-such.mcap")}).code, 1);

        QByteArray cut;
        {
            QFile whole(bags + "/r2_mcap_rgb8_uncompressed/r2_mcap_rgb8_uncompressed_0.mcap");
            QVERIFY(whole.open(QIODevice::ReadOnly));
            cut = whole.read(whole.size() * 6 / 10);
        }
        test::writeBytes(path("cut.mcap"), cut);
        const Run run = cli({"annotate", path("cut.mcap"), bags + "/r2_db3_jazzy_bgr8_png",
                             "--topic", "/camera/image_raw", "--project", path("bags.mlproj"),
                             "--dictionary", "DICT_6X6_250", "--report", path("bags.json")});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains(path("cut.mcap") + ": ") && run.err.contains("cut off at byte"),
                 qPrintable(run.err));
        QVERIFY2(run.err.contains("imported /camera/image_raw (sensor_msgs/msg/Image, 6 frames)"),
                 qPrintable(run.err));
        QFile report(path("bags.json"));
        QVERIFY(report.open(QIODevice::ReadOnly));
        const QJsonArray images =
            QJsonDocument::fromJson(report.readAll()).object().value("images").toArray();
        QVERIFY(images.size() > 6); // the db3 bag's topic and the frames before the cut
        int labels = 0;
        for (const QJsonValue &image : images) {
            QCOMPARE(image.toObject().value("bag").toObject().value("topic").toString(),
                     QString("/camera/image_raw"));
            labels += int(image.toObject().value("labels").toArray().size());
        }
        QCOMPARE(labels, 6 * int(images.size())); // six markers in every frame

        const Run missing = cli({"annotate", bags + "/r2_mono8_lz4.mcap", "--topic", "/nope",
                                 "--project", path("bags2.mlproj")});
        QCOMPARE(missing.code, 1);
        QVERIFY2(missing.err.contains("has no topic /nope (its topics: /camera/image_raw)"),
                 qPrintable(missing.err));
    }

    // A worker's buffers for one frame (the decoded image, thresholded copies, spectra: several
    // MB) come back from the process's heap for the next frame, not from the kernel page by page:
    // in a fresh process glibc handed them back each time, a quarter of annotate's time. Counted
    // as the annotate run's page faults over those of a run that starts, opens and stops.
    void framesReuseTheirBuffers()
    {
#if defined(__GLIBC__) && !defined(MARKERLABEL_SANITIZED)
        const auto childPageFaults = [] { // of the child processes reaped so far
            rusage usage{};
            getrusage(RUSAGE_CHILDREN, &usage);
            return usage.ru_minflt;
        };
        const QString project = path("faults.mlproj");
        long before = childPageFaults();
        const Run annotate = cli(
            {"annotate", path("demo"), "--project", project, "--passes", "default", "--jobs", "2"});
        QVERIFY2(annotate.code == 0, qPrintable(annotate.err));
        const long annotateFaults = childPageFaults() - before;
        before = childPageFaults();
        QCOMPARE(cli({"summary", "--project", project}).code, 0);
        const long startFaults = childPageFaults() - before;
        ProjectStore store;
        QVERIFY(store.open(project, ProjectStore::OpenMode::ReadOnly, nullptr));
        const int frames = store.frameCount();
        store.close();
        const double perFrame = double(annotateFaults - startFaults) / std::max(1, frames);
        qInfo("%ld page faults annotating %d frames, %ld starting: %.0f per frame", annotateFaults,
              frames, startFaults, perFrame);
        QVERIFY(frames >= 60);
        // A decoded 1280x720 grey frame alone is 225 pages.
        QVERIFY2(perFrame < 225, qPrintable(QString::number(perFrame)));
#else
        QSKIP("the allocator setting is glibc's (and AddressSanitizer has its own allocator)");
#endif
    }

    void annotateDemoWritesReport()
    {
        const Run r = cli({"annotate", path("demo"), "--project", path("demo.mlproj"), "--preset",
                           "rcll", "--jobs", "2", "--report", path("report.json")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY(r.err.contains("annotate:")); // plain progress lines when stderr is not a terminal
        QCOMPARE(test::reportSchemaProblems(path("report.json")), QString());
        const QJsonObject report = readJson(path("report.json"));
        const QJsonArray images = report.value("images").toArray();
        QVERIFY(images.size() >= 60);
        int labels = 0, flagged = 0;
        for (const QJsonValue &v : images) {
            const QJsonObject image = v.toObject();
            QVERIFY(!image.value("file").toString().startsWith('/'));
            QCOMPARE(image.value("width").toInt(), 1280);
            for (const QJsonValue &lv : image.value("labels").toArray()) {
                const QJsonObject l = lv.toObject();
                QVERIFY(MarkerSet::preset("rcll")->allows(l.value("id").toInt()));
                QCOMPARE(l.value("corners").toArray().size(), 4);
                QCOMPARE(l.value("box").toArray().size(), 4);
                ++labels;
            }
            // An empty frame is flagged only with a reason (then no_marker_found says it is empty).
            if (image.value("labels").toArray().isEmpty() &&
                image.value("flags").toArray().contains("needs_review"))
                QVERIFY(image.value("flags").toArray().contains("no_marker_found"));
            flagged += image.value("flags").toArray().contains("needs_review") ? 1 : 0;
        }
        QVERIFY(labels > 50);
        QVERIFY(flagged > 0 && flagged < images.size());
        QCOMPARE(report.value("summary").toObject().value("labels").toInt(), labels);
        QCOMPARE(report.value("detector")
                     .toObject()
                     .value("markers")
                     .toObject()
                     .value("dictionary")
                     .toString(),
                 QStringLiteral("DICT_ARUCO_ORIGINAL"));

        // `report` reproduces the same content from the project.
        QCOMPARE(
            cli({"report", "--project", path("demo.mlproj"), "--out", path("again.json")}).code, 0);
        QCOMPARE(readJson(path("again.json")).value("images"), report.value("images"));
        const Run summary = cli({"summary", "--project", path("demo.mlproj")});
        QCOMPARE(summary.code, 0);
        QVERIFY(summary.out.contains(QStringLiteral("labels:        %1").arg(labels)));

        // Annotating again adds nothing and keeps the labels.
        const Run again =
            cli({"annotate", path("demo"), "--project", path("demo.mlproj"), "--resume"});
        QCOMPARE(again.code, 0);
        QVERIFY2(again.out.contains("annotated 0 frames"), qPrintable(again.out));
    }

    void exportAndImportYolo()
    {
        // The annotated demo project from annotateDemoWritesReport, with unreviewed labels.
        const Run refused = cli({"export", "--project", path("demo.mlproj"), "--out", path("ds")});
        QCOMPARE(refused.code, 1); // nothing reviewed yet: nothing qualifies
        QVERIFY2(refused.err.contains("nothing to export"), qPrintable(refused.err));
        const Run ok =
            cli({"export", "--project", path("demo.mlproj"), "--out", path("ds"), "--include",
                 "all", "--format", "obb", "--split", "0.6,0.2,0.2", "--seed", "4"});
        QVERIFY2(ok.code == 0, qPrintable(ok.err));
        QVERIFY(ok.out.contains("left out"));
        QVERIFY(QFile::exists(path("ds/data.yaml")));
        QVERIFY(QFile::exists(path("ds/images/val")));
        const Run imported = cli({"import-yolo", path("ds"), "--project", path("fromyolo.mlproj")});
        QVERIFY2(imported.code == 0, qPrintable(imported.err));
        QVERIFY(imported.out.contains("imported"));
        ProjectStore store;
        QVERIFY(store.open(path("fromyolo.mlproj"), ProjectStore::OpenMode::OpenExisting, nullptr));
        QVERIFY(store.counts().labels > 0);
        // Into a foreign non-empty folder only with --force.
        QDir().mkpath(path("foreign"));
        test::writeBytes(path("foreign/keep.txt"), "x");
        QCOMPARE(cli({"export", "--project", path("demo.mlproj"), "--out", path("foreign"),
                      "--include", "all"})
                     .code,
                 1);
        QCOMPARE(cli({"export", "--project", path("demo.mlproj"), "--out", path("foreign"),
                      "--include", "all", "--force"})
                     .code,
                 0);
        QVERIFY(QFile::exists(path("foreign/keep.txt")));
    }

    void sweepWithTheTinyModel()
    {
        // ds (from exportAndImportYolo) has a test split; fromyolo.mlproj holds it as reviewed
        // frames.
        const Run r = cli({"sweep", "--project", path("fromyolo.mlproj"), "--model",
                           QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx"), "--out",
                           path("sweep")});
        QVERIFY2(r.code == 0, qPrintable(r.err + r.out));
        QFile csv(path("sweep/sweep.csv"));
        QVERIFY(csv.open(QIODevice::ReadOnly));
        const QList<QByteArray> lines = csv.readAll().trimmed().split('\n');
        QCOMPARE(
            lines[0],
            QByteArray("method,threshold,recognition_rate,misidentification_rate,correct,wrong_id,"
                       "false_detections,missed,ground_truth,detections"));
        QCOMPARE(lines.size(), 1 + 6 + 2);
        QVERIFY(lines[1].startsWith("model,0.30,"));
        QVERIFY(lines[7].startsWith("opencv_default,,"));
        QVERIFY(lines[8].startsWith("opencv_robust,,"));
        for (const char *f : {"sweep.json", "recognition.png", "recognition.svg",
                              "misidentification.png", "misidentification.svg"})
            QVERIFY2(QFile::exists(path("sweep/") + f), f);
        // Bad inputs: clear errors naming the file.
        const Run missing = cli({"sweep", "--project", path("fromyolo.mlproj"), "--model",
                                 path("nope.onnx"), "--out", path("s2")});
        QCOMPARE(missing.code, 1);
        QVERIFY(missing.err.contains("nope.onnx"));
        const Run shape = cli({"sweep", "--project", path("fromyolo.mlproj"), "--model",
                               QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_bad_shape.onnx"),
                               "--out", path("s3")});
        QCOMPARE(shape.code, 1);
        QVERIFY2(shape.err.contains("unexpected output shape"), qPrintable(shape.err));
        QCOMPARE(cli({"sweep", "--project", path("fromyolo.mlproj"), "--out", path("s4")}).code, 2);
        QCOMPARE(cli({"sweep", "--project", path("fromyolo.mlproj"), "--predictions", path("x"),
                      "--thresholds", "0.9:0.1:0.1", "--out", path("s5")})
                     .code,
                 2);
    }

    // assist on the annotated demo: suggestions made and counted, the second run infers
    // nothing, a model with foreign class names is refused with them listed.
    void assistWithTheTinyModel()
    {
        const QString model = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");
        // A copy: later tests compare against demo.mlproj as annotate left it.
        QVERIFY(QFile::copy(path("demo.mlproj"), path("assist.mlproj")));
        const Run first = cli(
            {"assist", "--project", path("assist.mlproj"), "--model", model, "--frames", "all"});
        QVERIFY2(first.code == 0, qPrintable(first.err + first.out));
        QVERIFY2(first.out.contains("(") && first.out.contains(" inferred, 0 from the cache)"),
                 qPrintable(first.out));
        const Run second = cli(
            {"assist", "--project", path("assist.mlproj"), "--model", model, "--frames", "all"});
        QVERIFY2(second.out.contains("(0 inferred,"), qPrintable(second.out));
        const QString suggestions =
            first.out.section(QStringLiteral("suggestions: "), 1).section(u' ', 0, 0);
        QVERIFY(suggestions.toInt() > 0);
        QVERIFY(second.out.contains(QStringLiteral("suggestions: %1 ").arg(suggestions)));
        const Run foreign =
            cli({"assist", "--project", path("assist.mlproj"), "--model",
                 QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_foreign_names.onnx")});
        QCOMPARE(foreign.code, 1);
        QVERIFY2(foreign.err.contains("'person'") && foreign.err.contains("'bicycle'"),
                 qPrintable(foreign.err));
        const Run missing =
            cli({"assist", "--project", path("assist.mlproj"), "--model", path("nope.onnx")});
        QCOMPARE(missing.code, 1);
        QVERIFY(missing.err.contains("nope.onnx"));
    }

    // SIGKILL at random moments: the project always opens, passes its integrity check, and
    // --resume completes the job with the same result as an uninterrupted run.
    void killedRunsResume()
    {
        QRandomGenerator rng(42);
        const QString project = path("killed.mlproj");
        for (int round = 0; round < 3; ++round) {
            QProcess p;
            p.start(QStringLiteral(MARKERLABEL_CLI),
                    {"annotate", path("demo"), "--project", project, "--resume", "--jobs", "2"});
            QVERIFY(p.waitForStarted());
            QTest::qWait(int(rng.bounded(50, 600)));
            p.kill(); // SIGKILL; a no-op if it already exited (never kill(0, ...): the whole group)
            p.waitForFinished();
            if (!QFile::exists(project))
                continue; // killed before it created the project: nothing was committed
            ProjectStore store;
            QString error;
            QVERIFY2(store.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                     qPrintable(error));
            QVERIFY(store.integrityCheck(&error));
        }
        const Run finish = cli({"annotate", path("demo"), "--project", project, "--resume"});
        QVERIFY2(finish.code == 0, qPrintable(finish.err));
        ProjectStore killed, clean;
        QVERIFY(killed.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QVERIFY(clean.open(path("demo.mlproj"), ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(killed.counts().done, clean.counts().done);
        QCOMPARE(killed.counts().labels, clean.counts().labels);
        QCOMPARE(killed.counts().pending, 0);
    }

    // `export` killed with SIGKILL at random moments: the project is untouched and sound, and the
    // next export into the same folder (no --force: the manifest says the folder is ours) gives a
    // valid dataset with exactly the files an uninterrupted export writes.
    void killedExportsLeaveAValidReexport()
    {
        const QStringList args{
            "export",    "--project", path("demo.mlproj"), "--out",     path("killed-set"),
            "--include", "all",       "--include-flagged", "--augment", "2",
            "--seed",    "4"};
        QRandomGenerator rng(11);
        for (int round = 0; round < 4; ++round) {
            QProcess p;
            p.start(QStringLiteral(MARKERLABEL_CLI), args);
            QVERIFY(p.waitForStarted());
            QTest::qWait(int(rng.bounded(40, 900)));
            p.kill(); // SIGKILL; a no-op if it already exited (never kill(0, ...): the whole group)
            p.waitForFinished();
            ProjectStore store;
            QString error;
            QVERIFY2(store.open(path("demo.mlproj"), ProjectStore::OpenMode::OpenExisting, &error),
                     qPrintable(error));
            QVERIFY2(store.integrityCheck(&error), qPrintable(error));
        }
        const Run finished = cli(args);
        QVERIFY2(finished.code == 0, qPrintable(finished.err + finished.out));
        QVERIFY(finished.out.contains("dataset:"));
        QStringList clean =
            cli(QStringList(args).replaceInStrings(path("killed-set"), path("clean-set"))).code == 0
                ? QDir(path("clean-set/images/train")).entryList(QDir::Files)
                : QStringList{"clean export failed"};
        QCOMPARE(QDir(path("killed-set/images/train")).entryList(QDir::Files), clean);
        QCOMPARE(QDir(path("killed-set/labels/train")).entryList(QDir::Files).size(), clean.size());
    }

    // The same, at chosen steps instead of random moments: strace kills the export just before
    // its n-th mkdirat / unlinkat / copy_file_range (an image) / renameat / fdatasync, in an empty
    // folder and over an earlier, different export. Whatever the step, the project stays sound and
    // the next export without --force writes exactly the files of an uninterrupted one.
    void exportKilledAtEachFileSystemStep_data()
    {
        QTest::addColumn<bool>("overEarlierExport");
        QTest::addColumn<QString>("syscall");
        QTest::addColumn<int>("n");
        // The export writes through directory descriptors: mkdirat, copy_file_range (an image),
        // unlinkat (files and empty folders), renameat (manifest, data.yaml, classes.txt).
        const QList<std::pair<const char *, QList<int>>> fresh{{"mkdirat", {1, 4, 8}},
                                                               {"copy_file_range", {1, 3, 30}},
                                                               {"renameat", {1, 3}},
                                                               {"fdatasync", {2}}};
        const QList<std::pair<const char *, QList<int>>> over{{"unlinkat", {1, 100, 200}},
                                                              {"mkdirat", {6}},
                                                              {"copy_file_range", {1, 2, 40}},
                                                              {"renameat", {1, 2, 4}},
                                                              {"fdatasync", {3}}};
        for (const auto &[syscall, steps] : fresh)
            for (int n : steps)
                QTest::addRow("empty folder, %s #%d", syscall, n)
                    << false << QString::fromLatin1(syscall) << n;
        for (const auto &[syscall, steps] : over)
            for (int n : steps)
                QTest::addRow("over an earlier export, %s #%d", syscall, n)
                    << true << QString::fromLatin1(syscall) << n;
    }
    void exportKilledAtEachFileSystemStep()
    {
        QFETCH(bool, overEarlierExport);
        QFETCH(QString, syscall);
        QFETCH(int, n);
        QProcess probe;
        probe.start(QStringLiteral("strace"), {"-f", "-qq", "-o", "/dev/null", "true"});
        if (!probe.waitForFinished(30000) || probe.exitStatus() != QProcess::NormalExit ||
            probe.exitCode() != 0)
            QSKIP("strace cannot trace here (not installed, or ptrace is not allowed)");

        const QStringList args{
            "export",    "--project", path("demo.mlproj"), "--out",  path("step-set"),
            "--include", "all",       "--include-flagged", "--seed", "4"};
        // Made once: an uninterrupted export's files, and an earlier export with augmented images
        // (files the next export does not write) that each row starts from.
        QStringList &cleanFiles = m_uninterruptedExportFiles;
        if (cleanFiles.isEmpty()) {
            const Run clean =
                cli(QStringList(args).replaceInStrings(path("step-set"), path("step-clean")));
            QVERIFY2(clean.code == 0, qPrintable(clean.err));
            cleanFiles = test::filesUnder(path("step-clean"));
            QVERIFY(cleanFiles.size() > 50);
            const Run earlier =
                cli(QStringList(args).replaceInStrings(path("step-set"), path("step-earlier"))
                    << "--augment"
                    << "1");
            QVERIFY2(earlier.code == 0, qPrintable(earlier.err));
            QVERIFY(test::filesUnder(path("step-earlier")).filter("_aug").size() > 10);
        }
        QVERIFY(QDir(path("step-set")).removeRecursively());
        if (overEarlierExport)
            QCOMPARE(QProcess::execute("cp", {"-a", path("step-earlier"), path("step-set")}), 0);

        QProcess killed;
        killed.start(
            QStringLiteral("strace"),
            QStringList{"-f", "-qq", "-o", "/dev/null", "-e", "trace=" + syscall, "-e",
                        QStringLiteral("inject=%1:signal=KILL:when=%2").arg(syscall).arg(n),
                        QStringLiteral(MARKERLABEL_CLI)}
                << args);
        QVERIFY(killed.waitForFinished(120000));
        QVERIFY2(killed.exitStatus() == QProcess::CrashExit,
                 "the export ended before the step it was to be killed at");

        ProjectStore store;
        QString error;
        QVERIFY2(store.open(path("demo.mlproj"), ProjectStore::OpenMode::OpenExisting, &error),
                 qPrintable(error));
        QVERIFY2(store.integrityCheck(&error), qPrintable(error));
        store.close();
        const Run again = cli(args);
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QCOMPARE(test::filesUnder(path("step-set")), cleanFiles);
    }

    // A collection annotated as three shards and merged gives the same labels as one run, with
    // image paths rebased onto the merged project's folder.
    void shardsMergeIntoOneRun()
    {
        QStringList parts;
        int framesInShards = 0;
        for (int i = 1; i <= 3; ++i) {
            const QString part = path(QStringLiteral("shards/part%1.mlproj").arg(i));
            QVERIFY(QDir().mkpath(path("shards")));
            const Run r = cli({"annotate", path("demo"), "--project", part, "--preset", "rcll",
                               "--shard", QStringLiteral("%1/3").arg(i)});
            QVERIFY2(r.code == 0, qPrintable(r.err));
            ProjectStore store;
            QVERIFY(store.open(part, ProjectStore::OpenMode::ReadOnly, nullptr));
            QVERIFY(store.frameCount() > 10);
            framesInShards += store.frameCount();
            parts << part;
        }
        QVERIFY(QDir().mkpath(path("merged")));
        const QString merged = path("merged/all.mlproj");
        const Run missing = cli(QStringList{"merge", "--project", path("merged/partial.mlproj")}
                                << parts.mid(0, 2));
        QCOMPARE(missing.code, 1);
        QVERIFY2(missing.err.contains("shards missing: 3/3"), qPrintable(missing.err));

        const Run r = cli(QStringList{"merge", "--project", merged} << parts);
        QVERIFY2(r.code == 0, qPrintable(r.err));
        // Each part says where its frames come from.
        QCOMPARE(r.out.count("  from " + QFileInfo(path("demo")).canonicalFilePath() + '\n'), 3);
        ProjectStore all, whole;
        QVERIFY(all.open(merged, ProjectStore::OpenMode::OpenExisting, nullptr));
        QVERIFY(whole.open(path("demo.mlproj"), ProjectStore::OpenMode::ReadOnly, nullptr));
        QCOMPARE(all.frameCount(), framesInShards);
        QCOMPARE(all.frameCount(), whole.frameCount());
        QVERIFY(all.integrityCheck());
        QStringList missingImages;
        auto labelsByName = [&missingImages](const ProjectStore &store) {
            QMap<QString, QStringList> out;
            const QHash<qint64, QList<Label>> labels = store.labelsByFrame();
            for (const Frame &f : store.frames()) {
                if (!QFile::exists(store.absolutePath(f.path)))
                    missingImages << f.path;
                QStringList items;
                for (const Label &l : labels.value(f.id))
                    items << QStringLiteral("%1 %2 %3 %4,%5")
                                 .arg(l.markerId)
                                 .arg(keyword(l.status), keyword(l.source))
                                 .arg(qRound(l.corners[0].x()))
                                 .arg(qRound(l.corners[0].y()));
                items.sort();
                out.insert(f.displayName, items);
            }
            return out;
        };
        QCOMPARE(labelsByName(all), labelsByName(whole));
        QVERIFY2(missingImages.isEmpty(), qPrintable(missingImages.join(' ')));
        QCOMPARE(all.counts().sequences, whole.counts().sequences);

        // Merging a shard again adds nothing; a project of another detector setup is refused.
        all.close();
        const Run again = cli({"merge", "--project", merged, parts[0]});
        QVERIFY2(again.out.contains("0 frames") && again.out.contains("already there"),
                 qPrintable(again.out));
        QCOMPARE(cli({"annotate", path("demo/stills"), "--project", path("other.mlproj"),
                      "--passes", "default"})
                     .code,
                 0);
        const Run foreign = cli({"merge", "--project", merged, path("other.mlproj")});
        QCOMPARE(foreign.code, 1);
        QVERIFY2(foreign.err.contains("other.mlproj") && foreign.err.contains("different detector"),
                 qPrintable(foreign.err));
        QCOMPARE(ProjectStore::filterCountsOf(merged).value(0), whole.frameCount());

        // A shard still being written is not merged.
        ProjectStore busy;
        QVERIFY(busy.open(parts[1], ProjectStore::OpenMode::OpenExisting, nullptr));
        const Run locked = cli({"merge", "--project", merged, parts[1]});
        QCOMPARE(locked.code, 1);
        QVERIFY2(locked.err.contains("still open"), qPrintable(locked.err));
    }
};

QTEST_GUILESS_MAIN(TestCliApp)
#include "tst_cliapp.moc"
