// Attacks on the promise that nothing a user owns is ever lost: the CLI's outputs driven the way
// users misuse them (the same folder in and out, --force over foreign files, links, names, two
// processes, damaged projects, full and read-only disks). Each test is a case an outside attack
// found, and failed on the code before its fix.
#include "datalossfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestDataLoss : public QObject, protected DataLossFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    // 1. export -> import-yolo -> export into the same folder: the second export reads the
    //    images it would replace. It is refused, and the dataset is untouched.
    void roundTripIntoTheSameFolderKeepsTheDataset_data()
    {
        QTest::addColumn<bool>("force");
        QTest::newRow("plain") << false;
        QTest::newRow("--force") << true;
    }
    void roundTripIntoTheSameFolderKeepsTheDataset()
    {
        QFETCH(bool, force);
        const QString ds = path(force ? "rt-force" : "rt");
        QCOMPARE(cli(exportArgs(path("a.mlproj"), ds)).code, 0);
        const QString project = ds + ".mlproj";
        const Run imported = cli({"import-yolo", ds, "--project", project});
        QVERIFY2(imported.code == 0, qPrintable(imported.err));
        const auto before = snapshot(ds);
        QStringList args = exportArgs(project, ds);
        if (force)
            args << "--force";
        const Run again = cli(args);
        QCOMPARE(again.code, 1);
        QVERIFY2(again.err.contains("holds files this project reads"), qPrintable(again.err));
        QCOMPARE(snapshot(ds), before);
    }

    // 2. --force writes beside foreign files, never over them, never lists them, never removes
    //    them - also on the next plain export and after a kill.
    void forceNeverTouchesForeignFiles_data()
    {
        QTest::addColumn<bool>("withFixedNames"); // a foreign data.yaml and classes.txt
        QTest::addColumn<bool>("killFirst");
        QTest::newRow("foreign images and labels with the export's names") << false << false;
        QTest::newRow("foreign data.yaml and classes.txt") << true << false;
        QTest::newRow("killed --force export, then a plain one") << false << true;
    }
    void forceNeverTouchesForeignFiles()
    {
        QFETCH(bool, withFixedNames);
        QFETCH(bool, killFirst);
        const QString foreign =
            path(QStringLiteral("foreign-%1-%2").arg(withFixedNames).arg(killFirst));
        // A foreign dataset with the names the export will use: a copy of a clean export with
        // different bytes in every file, and no manifest.
        for (const QString &rel : test::filesUnder(path("clean"))) {
            if (rel == QLatin1String("markerlabel-manifest.json"))
                continue;
            if (!withFixedNames &&
                (rel == QLatin1String("data.yaml") || rel == QLatin1String("classes.txt")))
                continue;
            QDir().mkpath(QFileInfo(foreign + u'/' + rel).absolutePath());
            test::writeBytes(foreign + u'/' + rel, "foreign " + rel.toUtf8());
        }
        const auto before = snapshot(foreign);
        QStringList args = exportArgs(path("a.mlproj"), foreign) << "--force";
        if (killFirst) {
            QProcess killed;
            killed.start("strace",
                         QStringList{"-f", "-qq", "-o", "/dev/null", "-e", "trace=copy_file_range",
                                     "-e", "inject=copy_file_range:signal=KILL:when=5",
                                     MARKERLABEL_CLI}
                             << args);
            QVERIFY(killed.waitForFinished(120000));
            if (killed.exitStatus() != QProcess::CrashExit)
                QSKIP("strace cannot inject a kill here");
        }
        const Run forced = cli(args);
        if (withFixedNames) {
            QCOMPARE(forced.code, 1);
            QVERIFY2(forced.err.contains("data.yaml was not written by MarkerLabel"),
                     qPrintable(forced.err));
        } else {
            QVERIFY2(forced.code == 0, qPrintable(forced.err + forced.out));
            QVERIFY(forced.out.contains("renamed:"));
            const Run plain = cli(exportArgs(path("a.mlproj"), foreign));
            QVERIFY2(plain.code == 0, qPrintable(plain.err));
            const QJsonObject manifest = QJsonDocument::fromJson([&] {
                                             QFile f(foreign + "/markerlabel-manifest.json");
                                             f.open(QIODevice::ReadOnly);
                                             return f.readAll();
                                         }())
                                             .object();
            for (const QJsonValue &v : manifest.value("files").toArray())
                QVERIFY2(!before.contains(v.toString()),
                         qPrintable("a foreign file is listed: " + v.toString()));
        }
        const auto after = snapshot(foreign);
        for (auto it = before.cbegin(); it != before.cend(); ++it)
            QVERIFY2(after.value(it.key()) == it.value(),
                     qPrintable("foreign file changed or gone: " + it.key()));
    }

    // 3. Links inside --out (or --out itself a link) never lead a write outside it.
    void symlinksNeverLeadOutside_data()
    {
        QTest::addColumn<QString>("linkName"); // inside the dataset folder; "." = the folder itself
        QTest::addColumn<bool>("linkToFolder");
        QTest::newRow("data.yaml") << "data.yaml" << false;
        QTest::newRow("classes.txt") << "classes.txt" << false;
        QTest::newRow("manifest") << "markerlabel-manifest.json" << false;
        QTest::newRow("images/") << "images" << true;
        QTest::newRow("labels/train/") << "labels/train" << true;
        QTest::newRow("--out itself") << "." << true;
    }
    void symlinksNeverLeadOutside()
    {
        QFETCH(QString, linkName);
        QFETCH(bool, linkToFolder);
        const QString tag = QString(linkName).replace('/', '_').replace('.', '_');
        const QString outside = path("outside-" + tag);
        QDir().mkpath(outside);
        test::writeBytes(outside + "/precious.txt", "precious");
        const QString target = linkToFolder ? outside : outside + "/precious.txt";
        QString out = path("linked-" + tag);
        for (bool ours :
             {false, true}) { // into a folder with an earlier export of ours, and a foreign one
            QDir(out).removeRecursively();
            QFile::remove(out);
            if (ours)
                QCOMPARE(cli(exportArgs(path("a.mlproj"), out)).code, 0);
            else
                QDir().mkpath(out);
            QString runOut = out;
            if (linkName == QLatin1String(".")) {
                QDir(out).removeRecursively();
                runOut = mustLink(target, out);
            } else {
                QDir().mkpath(QFileInfo(out + u'/' + linkName).absolutePath());
                QFileInfo(out + u'/' + linkName).isDir()
                    ? (void)QDir(out + u'/' + linkName).removeRecursively()
                    : (void)QFile::remove(out + u'/' + linkName);
                mustLink(target, out + u'/' + linkName);
            }
            const auto before = snapshot(outside);
            const Run r = cli(exportArgs(path("a.mlproj"), runOut) << "--force");
            QCOMPARE(snapshot(outside), before);
            QVERIFY2(r.code == 1, qPrintable(r.out));
            QVERIFY2(r.err.contains("link") || r.err.contains("not written by MarkerLabel"),
                     qPrintable(r.err));
        }
    }

    // 4. No output path may be the project (any name of it), its -wal, an input or a frame.
    void outputsNeverOverwriteTheProject_data()
    {
        QTest::addColumn<QString>("command");
        QTest::addColumn<QString>(
            "output"); // "project", "wal", "symlink", "hardlink", "input", "frame"
        for (const char *command : {"report", "annotate"})
            for (const char *output : {"project", "wal", "symlink", "hardlink", "input", "frame"})
                QTest::addRow("%s --%s %s", command,
                              command == QByteArray("report") ? "out" : "report", output)
                    << command << output;
    }
    void outputsNeverOverwriteTheProject()
    {
        QFETCH(QString, command);
        QFETCH(QString, output);
        const QString project = path(QStringLiteral("out-%1-%2.mlproj").arg(command, output));
        QFile::remove(project);
        QVERIFY(QFile::copy(path("a.mlproj"), project));
        const QString input = path("demo/stills");
        const QString frame = path("demo/stills/IMG_0001.jpg");
        QString target = project;
        if (output == "wal")
            target = project + "-wal";
        else if (output == "symlink")
            target = mustLink(project, path("link-" + command + ".json"));
        else if (output == "hardlink") {
            target = path("hard-" + command + ".json");
            QFile::remove(target);
            QCOMPARE(::link(QFile::encodeName(project).constData(),
                            QFile::encodeName(target).constData()),
                     0);
        } else if (output == "input")
            target = input;
        else if (output == "frame")
            target = frame;
        const QByteArray projectBytes = fileHash(project);
        const QByteArray frameBytes = fileHash(frame);
        const Run r = command == "report"
                          ? cli({"report", "--project", project, "--out", target})
                          : cli({"annotate", input, "--project", project, "--report", target});
        QVERIFY2(r.code != 0, qPrintable(r.out));
        QVERIFY2(r.err.contains("refusing to write"), qPrintable(r.err));
        QCOMPARE(fileHash(frame), frameBytes);
        if (command == "report")
            QCOMPARE(fileHash(project), projectBytes);
        ProjectStore store;
        QString error;
        QVERIFY2(store.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                 qPrintable(error));
        QVERIFY(store.frameCount() > 0);
    }

    // 6. A damaged page: every command refuses the project and leaves it byte for byte.
    void damagedProjectIsRefusedUntouched_data()
    {
        QTest::addColumn<QString>("table");
        QTest::addColumn<bool>("zeroes"); // zeroes, else random bytes
        QTest::newRow("labels page zeroed") << "labels" << true;
        QTest::newRow("frames page random") << "frames" << false;
    }
    void damagedProjectIsRefusedUntouched()
    {
        QFETCH(QString, table);
        QFETCH(bool, zeroes);
        const QString project = path("damaged-" + table + ".mlproj");
        QFile::remove(project);
        QVERIFY(QFile::copy(path("a.mlproj"), project));
        QFile::setPermissions(project, QFile::ReadOwner | QFile::WriteOwner);
        QVERIFY(test::damageTablePage(project, table, zeroes));
        const QByteArray before = fileHash(project);
        const QList<QStringList> commands{
            {"summary", "--project", project},
            {"report", "--project", project, "--out", path("damaged.json")},
            exportArgs(project, path("damaged-out")) << "--negatives"
                                                     << "1",
            {"annotate", path("demo/stills"), "--project", project},
        };
        for (const QStringList &args : commands) {
            const Run r = cli(args);
            QVERIFY2(r.code == 1, qPrintable(args.first() + ": " + r.out));
            QVERIFY2(r.err.contains("damaged"), qPrintable(args.first() + ": " + r.err));
            QCOMPARE(fileHash(project), before);
        }
        QVERIFY(!QFileInfo::exists(path("damaged-out/data.yaml")));
    }

    // 7. One writer per project file, whatever name or link it is opened by.
    void oneWriterPerFileHoweverNamed_data()
    {
        QTest::addColumn<QString>("spelling");
        QTest::newRow("hard link") << "hardlink";
        QTest::newRow("symbolic link") << "symlink";
        QTest::newRow("same name") << "same";
    }
    void oneWriterPerFileHoweverNamed()
    {
        QFETCH(QString, spelling);
        const QString project = path("writer-" + spelling + ".mlproj");
        QFile::remove(project);
        QVERIFY(QFile::copy(path("a.mlproj"), project));
        QFile::setPermissions(project, QFile::ReadOwner | QFile::WriteOwner);
        QString other = project;
        if (spelling == "hardlink") {
            other = path("writer-hard-other.mlproj");
            QFile::remove(other);
            QCOMPARE(::link(QFile::encodeName(project).constData(),
                            QFile::encodeName(other).constData()),
                     0);
        } else if (spelling == "symlink") {
            other = mustLink(project, path("writer-sym-other.mlproj"));
        }
        {
            ProjectStore holder;
            QString error;
            QVERIFY2(holder.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                     qPrintable(error));
            const Run r = cli({"annotate", path("demo/stills"), "--project", other});
            QCOMPARE(r.code, 1);
            QVERIFY2(r.err.contains("open in another process"), qPrintable(r.err));
        }
        // Two annotates at once, one per name: at most one writes; the file stays sound.
        QProcess first, second;
        first.start(MARKERLABEL_CLI,
                    {"annotate", path("demo"), "--project", project, "--passes", "default"});
        second.start(MARKERLABEL_CLI,
                     {"annotate", path("demo"), "--project", other, "--passes", "default"});
        QVERIFY(first.waitForFinished(120000) && second.waitForFinished(120000));
        for (QProcess *p :
             {&first, &second}) // a refused one says why; both may succeed one after the other
            if (p->exitCode() != 0)
                QVERIFY2(QString::fromUtf8(p->readAllStandardError())
                             .contains("open in another process"),
                         "wrong refusal");
        ProjectStore check;
        QString error;
        QVERIFY2(check.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                 qPrintable(error));
        QVERIFY2(check.integrityCheck(&error), qPrintable(error));
        const QList<Frame> frames = check.frames();
        QSet<QString> paths;
        for (const Frame &f : frames)
            paths.insert(f.path);
        QCOMPARE(paths.size(), frames.size());
        int labels = 0;
        for (const auto &list : check.labelsByFrame())
            labels += int(list.size());
        ProjectStore reference;
        QVERIFY(reference.open(path("a.mlproj"), ProjectStore::OpenMode::OpenExisting, nullptr));
        int referenceLabels = 0;
        for (const auto &list : reference.labelsByFrame())
            referenceLabels += int(list.size());
        QVERIFY2(labels <= referenceLabels + referenceLabels / 2,
                 "labels were duplicated by two writers");
    }

    // 8. Two exports into one folder at once: the second is refused while the first runs.
    void oneExportPerFolder()
    {
        const QString out = path("busy-out");
        {
            OutputFolder holder;
            QString error;
            QVERIFY2(holder.open(out, &error), qPrintable(error));
            const Run r = cli(exportArgs(path("a.mlproj"), out));
            QCOMPARE(r.code, 1);
            QVERIFY2(r.err.contains("another MarkerLabel export is writing"), qPrintable(r.err));
        }
        QProcess detect, obb;
        detect.start(MARKERLABEL_CLI, exportArgs(path("a.mlproj"), out));
        obb.start(MARKERLABEL_CLI, exportArgs(path("a.mlproj"), out) << "--format"
                                                                     << "obb");
        QVERIFY(detect.waitForFinished(120000) && obb.waitForFinished(120000));
        QVERIFY(detect.exitCode() == 0 || obb.exitCode() == 0);
        // Whatever the interleaving, the folder is one export's and the next export is clean.
        const Run again = cli(exportArgs(path("a.mlproj"), out));
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QCOMPARE(test::filesUnder(out), test::filesUnder(path("clean")));
    }

    // 14. demo into a folder with files of the user's.
    void demoRefusesAForeignFolder()
    {
        const QString dir = path("mine");
        QDir().mkpath(dir + "/stills");
        test::writeBytes(dir + "/stills/IMG_0001.jpg", "my holiday photo");
        const Run r = cli({"demo", dir});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("not empty"), qPrintable(r.err));
        QFile f(dir + "/stills/IMG_0001.jpg");
        QVERIFY(f.open(QIODevice::ReadOnly));
        QCOMPARE(f.readAll(), QByteArray("my holiday photo"));
        QVERIFY(!QFileInfo::exists(dir + "/ground_truth.json"));
        // An earlier demo is written over (the same seed gives the same bytes).
        QCOMPARE(cli({"demo", path("demo"), "--seed", "1"}).code, 0);
    }

    // 12. On a full disk or a read-only folder, messages say so (not "damaged", not "open in
    // another
    //     process"), nothing is left half-made, and commands that only read still work.
    void fullDiskAndReadOnlyFolderSayWhatIsWrong()
    {
        if (!test::runningAsRoot())
            QSKIP("mounting a small file system needs root");
        const QString small = path("small");
        QDir().mkpath(small);
        if (QProcess::execute("mount", {"-t", "tmpfs", "-o", "size=6m", "tmpfs", small}) != 0)
            QSKIP("cannot mount a tmpfs here");
        auto unmount = qScopeGuard([&] { QProcess::execute("umount", {"-l", small}); });
        const QString project = small + "/p.mlproj";
        QVERIFY(QFile::copy(path("a.mlproj"), project));
        // Fill the disk.
        {
            QFile filler(small + "/filler");
            QVERIFY(filler.open(QIODevice::WriteOnly));
            const QByteArray block(64 * 1024, 'x');
            while (filler.write(block) == block.size() && filler.flush()) {
            }
        }
        const Run full = cli({"annotate", path("demo/sequence_a"), "--project", project});
        QCOMPARE(full.code, 1);
        QVERIFY2(full.err.contains("full") && !full.err.contains("damaged"), qPrintable(full.err));
        const Run fresh =
            cli({"annotate", path("demo/stills"), "--project", small + "/new.mlproj"});
        QCOMPARE(fresh.code, 1);
        QVERIFY2(fresh.err.contains("full"), qPrintable(fresh.err));
        QVERIFY(!QFileInfo::exists(small + "/new.mlproj"));
        QFile::remove(small + "/filler");
        ProjectStore check;
        QString error;
        QVERIFY2(check.open(project, ProjectStore::OpenMode::OpenExisting, &error),
                 qPrintable(error));
        QVERIFY2(check.integrityCheck(&error), qPrintable(error));
        check.close();

        QCOMPARE(QProcess::execute("mount", {"-o", "remount,ro", small}), 0);
        const Run summary = cli({"summary", "--project", project});
        QVERIFY2(summary.code == 0, qPrintable(summary.err));
        QVERIFY(summary.out.contains("frames:"));
        const Run report = cli({"report", "--project", project, "--out", path("ro-report.json")});
        QVERIFY2(report.code == 0, qPrintable(report.err));
        const Run write = cli({"annotate", path("demo/stills"), "--project", project});
        QCOMPARE(write.code, 1);
        QVERIFY2(write.err.contains("read-only") && !write.err.contains("another process"),
                 qPrintable(write.err));
        const Run merged = cli({"merge", project, "--project", path("from-ro.mlproj")});
        QVERIFY2(merged.code == 0, qPrintable(merged.err));
        QVERIFY2(!merged.err.contains("still open"), qPrintable(merged.err));
    }

    // The export inside its own input folder: re-annotating the folder does not import the copies.
    void exportInsideTheInputIsNotImportedAgain()
    {
        const QString input = path("input-with-export");
        QVERIFY(QDir().mkpath(input));
        for (const QString &name : QDir(path("demo/stills")).entryList(QDir::Files))
            QVERIFY(QFile::copy(path("demo/stills/") + name, input + u'/' + name));
        const QString project = path("input-with-export.mlproj");
        QCOMPARE(cli({"annotate", input, "--project", project}).code, 0);
        ProjectStore store;
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        const qint64 frames = store.frameCount();
        store.close();
        const Run exported = cli(exportArgs(project, input + "/dataset"));
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
        const Run again = cli({"annotate", input, "--project", project});
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QVERIFY2(again.err.contains("not imported again"), qPrintable(again.err));
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.frameCount(), frames);
        store.close();
        // The same images copied elsewhere (no manifest) are found by their bytes.
        const QString copies = path("copied-stills");
        QDir().mkpath(copies);
        for (const QString &name : QDir(input).entryList({"*.jpg"}, QDir::Files))
            QVERIFY(QFile::copy(input + u'/' + name, copies + "/copy_" + name));
        const Run copied = cli({"annotate", copies, "--project", project});
        QVERIFY2(copied.code == 0, qPrintable(copied.err));
        QVERIFY2(copied.err.contains("the same image as"), qPrintable(copied.err));
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.frameCount(), frames);
    }
};

QTEST_GUILESS_MAIN(TestDataLoss)
#include "tst_dataloss.moc"
