// Inputs users misuse, through the CLI: two videos of one name, stale locks and failed commands,
// models the sweep cannot use, reads without bound, labels of no area, Roboflow's layout, an
// interrupted import. Each test is a case an outside attack found, and failed on the code before
// its fix.
#include "datalossfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestMisusedInputs : public QObject, protected DataLossFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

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
};

QTEST_GUILESS_MAIN(TestMisusedInputs)
#include "tst_misusedinputs.moc"
