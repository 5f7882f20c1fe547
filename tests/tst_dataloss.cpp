// Attacks on the promise that nothing a user owns is ever lost: the CLI driven the way users misuse
// it (the same folder in and out, --force over foreign files, links, names, two processes, damaged
// projects). Each test is a case an outside attack found, and failed on the code before its fix.
#include "files/outputfolder.h"
#include "project/projectstore.h"
#include "testsupport.h"

#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QScopeGuard>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <csignal>

#include <sys/stat.h>
#include <unistd.h>

using namespace markerlabel;

namespace {
using test::fileHash;
using test::snapshot;

using Run = test::CliRun;
Run cli(const QStringList &args, int timeoutMs = 120000)
{
    return test::runCli(args, timeoutMs);
}

QString mustLink(const QString &target, const QString &link)
{
    QFile::remove(link);
    if (::symlink(QFile::encodeName(target).constData(), QFile::encodeName(link).constData()) != 0)
        qFatal("symlink %s", qPrintable(link));
    return link;
}

void writeVideo(const QString &path, int frames, int seed)
{
    QDir().mkpath(QFileInfo(path).absolutePath());
    cv::VideoWriter writer(path.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(160, 120));
    for (int i = 0; i < frames; ++i)
        writer.write(
            cv::Mat(120, 160, CV_8UC3, cv::Scalar((seed * 80 + i * 5) % 256, seed * 60 % 256, 40)));
}
} // namespace

class TestDataLoss : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    QStringList exportArgs(const QString &project, const QString &out) const
    {
        return {"export", "--project",         project,  "--out", out, "--include",
                "all",    "--include-flagged", "--seed", "4"};
    }

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        QCOMPARE(cli({"demo", path("demo"), "--seed", "1"}).code, 0);
        const Run annotated =
            cli({"annotate", path("demo"), "--project", path("a.mlproj"), "--preset", "rcll"});
        QVERIFY2(annotated.code == 0, qPrintable(annotated.err));
        const Run exported = cli(exportArgs(path("a.mlproj"), path("clean")));
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
    }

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

    // 5. Two videos of the same name in different folders: all frames of both, never mixed.
    void videosWithTheSameNameStayApart_data()
    {
        QTest::addColumn<bool>("longFirst");
        QTest::newRow("36 then 12 frames") << true;
        QTest::newRow("12 then 36 frames") << false;
    }
    void videosWithTheSameNameStayApart()
    {
        QFETCH(bool, longFirst);
        const QString a = path("videos/a/clip.avi"), b = path("videos/b/clip.avi");
        writeVideo(a, 36, 1);
        writeVideo(b, 12, 2);
        const QString project = path(longFirst ? "clips1.mlproj" : "clips2.mlproj");
        const Run r = cli({"annotate", longFirst ? a : b, longFirst ? b : a, "--project", project});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        ProjectStore store;
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.frameCount(), 48);
        // Every frame's pixels come from its own video: b's frames are the greener ones.
        int fromA = 0, fromB = 0;
        for (const Frame &f : store.frames()) {
            const cv::Mat image = cv::imread(store.absolutePath(f.path).toStdString());
            QVERIFY(!image.empty());
            const bool looksLikeB = image.at<cv::Vec3b>(60, 80)[1] > 90;
            (looksLikeB ? fromB : fromA) += 1;
        }
        QCOMPARE(fromA, 36);
        QCOMPARE(fromB, 12);
        // Running again adds nothing twice.
        store.close();
        const Run again = cli({"annotate", a, b, "--project", project});
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.frameCount(), 48);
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

    // 12. Stale lock files and failed commands leave nothing in the way.
    void staleLockAndFailedCommandsLeaveNothing()
    {
        const QString project = path("stale.mlproj");
        test::writeBytes(project + ".lock", ""); // an empty lock file of an old version
        const Run r = cli({"annotate", path("demo/stills"), "--project", project});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const Run failedImport =
            cli({"import-yolo", path("no-such-dataset"), "--project", path("new-import.mlproj")});
        QCOMPARE(failedImport.code, 1);
        QVERIFY(!QFileInfo::exists(path("new-import.mlproj")));
        const Run failedMerge =
            cli({"merge", path("no-such-part.mlproj"), "--project", path("new-merge.mlproj")});
        QCOMPARE(failedMerge.code, 1);
        QVERIFY(!QFileInfo::exists(path("new-merge.mlproj")));
    }

    // 9. A frame the model cannot use is named and skipped, the rest evaluated; metadata that
    //    asks for a huge input is refused.
    void sweepSkipsFramesTheModelCannotUse()
    {
        const QString ds = path("thin");
        // The test split is one 1280x9 image, as in the report.
        for (const char *sub : {"images/test", "labels/test", "images/train", "labels/train"})
            QDir().mkpath(ds + "/" + sub);
        test::writeBytes(ds + "/data.yaml", "test: images/test\nval: images/train\ntrain: "
                                            "images/train\nnames: {0: 'C-CS1-O', 1: '102'}\n");
        QVERIFY(cv::imwrite((ds + "/images/test/wide.png").toStdString(),
                            cv::Mat(9, 1280, CV_8UC3, cv::Scalar(200, 200, 200))));
        QVERIFY(cv::imwrite((ds + "/images/train/marker.png").toStdString(),
                            test::imageWithMarker(101, 120, 200, 150)));
        test::writeBytes(ds + "/labels/train/marker.txt",
                         "0 0.406250 0.437500 0.187500 0.250000\n");
        test::writeBytes(ds + "/labels/test/wide.txt", "");
        const Run imported = cli({"import-yolo", ds, "--project", path("thin.mlproj")});
        QVERIFY2(imported.code == 0, qPrintable(imported.err));
        const Run r =
            cli({"sweep", "--project", path("thin.mlproj"), "--model",
                 MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx", "--out", path("thin-sweep")});
        QVERIFY2(r.code == 0 || r.code == 1, qPrintable(r.err));
        QFile csv(path("thin-sweep/sweep.csv"));
        QVERIFY2(csv.open(QIODevice::ReadOnly), qPrintable(r.err));
        QCOMPARE(QString::fromUtf8(csv.readAll()).count("\nmodel,"), 6);
        QVERIFY2(!r.out.contains("no threshold recommended: \n"), qPrintable(r.out));

        QFile model(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");
        QVERIFY(model.open(QIODevice::ReadOnly));
        QByteArray bytes = model.readAll();
        QVERIFY(bytes.contains("[64, 64]"));
        bytes.replace("[64, 64]", "[99999 ]"); // the same length, so the protobuf stays sound
        test::writeBytes(path("huge.onnx"), bytes);
        const Run huge = cli({"sweep", "--project", path("thin.mlproj"), "--model",
                              path("huge.onnx"), "--out", path("huge-sweep")});
        QCOMPARE(huge.code, 1);
        QVERIFY2(huge.err.contains("99999") && huge.err.contains("huge.onnx"),
                 qPrintable(huge.err));
    }

    // 10. A label file or image that is a FIFO, a device or huge is refused by name; nothing hangs.
    void unboundedReadsAreRefused_data()
    {
        QTest::addColumn<QString>(
            "what"); // "fifo-label", "zero-label", "big-label", "fifo-image", "zero-image"
        for (const char *w : {"fifo-label", "zero-label", "big-label", "fifo-image", "zero-image"})
            QTest::newRow(w) << w;
    }
    void unboundedReadsAreRefused()
    {
        QFETCH(QString, what);
        const QString ds = path("unbounded-" + what);
        QDir().mkpath(ds + "/images/train");
        QDir().mkpath(ds + "/labels/train");
        test::writeBytes(ds + "/classes.txt", "C-CS1-O\n");
        QVERIFY(cv::imwrite((ds + "/images/train/good.png").toStdString(),
                            test::imageWithMarker(101, 120, 200, 150)));
        test::writeBytes(ds + "/labels/train/good.txt", "0 0.406250 0.437500 0.187500 0.250000\n");
        QString victim;
        if (what.endsWith("label")) {
            QVERIFY(cv::imwrite((ds + "/images/train/bad.png").toStdString(),
                                test::imageWithMarker(101, 120, 200, 150)));
            victim = ds + "/labels/train/bad.txt";
        } else {
            victim = ds + "/images/train/bad.png";
        }
        if (what.startsWith("fifo"))
            QCOMPARE(::mkfifo(QFile::encodeName(victim).constData(), 0644), 0);
        else if (what.startsWith("zero"))
            mustLink("/dev/zero", victim);
        else {
            QFile big(victim);
            QVERIFY(big.open(QIODevice::WriteOnly));
            QVERIFY(big.resize(40LL << 20)); // sparse: 40 MB of label file
        }
        const Run r =
            cli({"import-yolo", ds, "--project", path("unbounded-" + what + ".mlproj")}, 60000);
        QVERIFY2(r.code == 1, qPrintable(r.err));
        QVERIFY2(r.err.contains(QFileInfo(victim).fileName()), qPrintable(r.err));
        if (what == "big-label") // refused for its size, not read and found wanting
            QVERIFY2(r.err.contains("more than a label file may have"), qPrintable(r.err));
        QVERIFY2(r.out.contains("imported 1 frames"), qPrintable(r.out));
        if (what.endsWith("image")) { // the same file through annotate
            const Run a = cli({"annotate", ds + "/images/train", "--project",
                               path("unbounded-a-" + what + ".mlproj")},
                              60000);
            QVERIFY2(a.code == 1, qPrintable(a.err));
            QVERIFY2(a.err.contains("bad.png") && a.err.contains("not a regular file"),
                     qPrintable(a.err));
        }
    }

    // 13. Degenerate labels: a zero-size box is refused with its line; identical lines are read
    // once
    //     and the export counts what it writes.
    void degenerateLabels()
    {
        const QString ds = path("degenerate");
        QDir().mkpath(ds + "/images/train");
        QDir().mkpath(ds + "/labels/train");
        test::writeBytes(ds + "/classes.txt", "C-CS1-O\n");
        int x = 200; // three images, not three copies of one (those would be one frame)
        for (const char *name : {"zero", "repeated", "other"})
            QVERIFY(
                cv::imwrite(QStringLiteral("%1/images/train/%2.png").arg(ds, name).toStdString(),
                            test::imageWithMarker(101, 120, x++, 150)));
        test::writeBytes(ds + "/labels/train/zero.txt", "0 0.5 0.5 0 0\n");
        QByteArray repeated;
        for (int i = 0; i < 1000; ++i)
            repeated += "0 0.406250 0.437500 0.187500 0.250000\n";
        test::writeBytes(ds + "/labels/train/repeated.txt", repeated);
        test::writeBytes(ds + "/labels/train/other.txt",
                         "0 0.406250 0.437500 0.187500 0.250000\n0 0.1 0.1 0.05 0.05\n");
        const Run r = cli({"import-yolo", ds, "--project", path("degenerate.mlproj")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("zero.txt line 1") && r.err.contains("zero width or height"),
                 qPrintable(r.err));
        QVERIFY2(r.out.contains("imported 2 frames (3 labels"), qPrintable(r.out));
        const Run e = cli({"export", "--project", path("degenerate.mlproj"), "--out",
                           path("degenerate-out"), "--resplit", "--split", "1,1,0"});
        QVERIFY2(e.code == 0, qPrintable(e.err));
        QVERIFY2(e.out.contains("included: 2 images (3 labels"), qPrintable(e.out));
        int lines = 0;
        for (const QString &rel : test::filesUnder(path("degenerate-out")))
            if (rel.startsWith("labels/")) {
                QFile f(path("degenerate-out/") + rel);
                QVERIFY(f.open(QIODevice::ReadOnly));
                lines += int(f.readAll().count('\n'));
            }
        QCOMPARE(lines, 3);
    }

    // 16. A Roboflow export ("../train/images" beside train/ valid/ test/) imports; a split folder
    //     that does not exist is an error naming it.
    void roboflowLayoutImports()
    {
        const QString ds = path("roboflow");
        int x = 200; // three images, not three copies of one (those would be one frame)
        for (const char *split : {"train", "valid", "test"}) {
            QDir().mkpath(QStringLiteral("%1/%2/images").arg(ds, split));
            QDir().mkpath(QStringLiteral("%1/%2/labels").arg(ds, split));
            QVERIFY(cv::imwrite(QStringLiteral("%1/%2/images/a.jpg").arg(ds, split).toStdString(),
                                test::imageWithMarker(101, 120, x++, 150)));
            test::writeBytes(QStringLiteral("%1/%2/labels/a.txt").arg(ds, split),
                             "0 0.406250 0.437500 0.187500 0.250000\n");
        }
        test::writeBytes(
            ds + "/data.yaml",
            "train: ../train/images\nval: ../valid/images\ntest: ../test/images\n\n"
            "nc: 1\nnames: ['C-CS1-O']\n\nroboflow:\n  workspace: rcll\n  project: markers\n"
            "  version: 3\n  license: CC BY 4.0\n  url: https://universe.roboflow.com/x\n");
        const Run r = cli({"import-yolo", ds, "--project", path("roboflow.mlproj")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        QVERIFY2(r.out.contains("imported 3 frames (3 labels"), qPrintable(r.out));

        test::writeBytes(ds + "/data.yaml",
                         "train: ../train/images\nval: ../missing/images\nnames: ['C-CS1-O']\n");
        const Run missing = cli({"import-yolo", ds, "--project", path("roboflow2.mlproj")});
        QCOMPARE(missing.code, 1);
        QVERIFY2(missing.err.contains("missing/images") && missing.err.contains("does not exist"),
                 qPrintable(missing.err));
        QVERIFY2(missing.out.contains("imported 1 frames"), qPrintable(missing.out));
    }

    // 11. Ctrl+C stops import-yolo (and every long command) cleanly, keeping what was done.
    void interruptStopsImportYolo()
    {
        const QString ds = path("many");
        QDir().mkpath(ds + "/images/train");
        QDir().mkpath(ds + "/labels/train");
        test::writeBytes(ds + "/classes.txt", "C-CS1-O\n");
        const cv::Mat image = test::imageWithMarker(101, 120, 200, 150);
        std::vector<uchar> png;
        cv::imencode(".png", image, png);
        for (int i = 0; i < 3000; ++i) {
            test::writeBytes(
                QStringLiteral("%1/images/train/f%2.png").arg(ds).arg(i, 5, 10, QChar('0')),
                QByteArray(reinterpret_cast<const char *>(png.data()), qsizetype(png.size())));
            test::writeBytes(
                QStringLiteral("%1/labels/train/f%2.txt").arg(ds).arg(i, 5, 10, QChar('0')),
                "0 0.406250 0.437500 0.187500 0.250000\n");
        }
        QProcess p;
        p.start(MARKERLABEL_CLI, {"import-yolo", ds, "--project", path("many.mlproj")});
        QVERIFY(p.waitForStarted());
        // Once some frames are in (a reader may look while the importer writes).
        QTRY_VERIFY_WITH_TIMEOUT(QFileInfo::exists(path("many.mlproj")) &&
                                     ProjectStore::filterCountsOf(path("many.mlproj")).value(0) > 0,
                                 30000);
        ::kill(pid_t(p.processId()), SIGINT);
        QVERIFY(p.waitForFinished(60000));
        QCOMPARE(p.exitStatus(), QProcess::NormalExit);
        QCOMPARE(p.exitCode(), 1);
        QVERIFY2(QString::fromUtf8(p.readAllStandardError()).contains("interrupted"),
                 "no word of the interruption");
        ProjectStore store;
        QString error;
        QVERIFY2(store.open(path("many.mlproj"), ProjectStore::OpenMode::OpenExisting, &error),
                 qPrintable(error));
        QVERIFY(store.integrityCheck(&error));
        QVERIFY(store.frameCount() < 3000);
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
