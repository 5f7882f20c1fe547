// Hostile and unusual files and projects through the real CLI: an image overwritten after
// annotation (by another of the same byte size, or of other proportions with its time kept),
// names that are not UTF-8 or hold control characters, a merged part that points outside its
// tree or copies another's images, a project through a linked folder or with a name too long for
// its side files, a TIFF that claims 30000x30000, and datasets whose images are refused or doubled.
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

class TestHostileFiles : public QObject, protected FreshFolders
{
    Q_OBJECT
private slots:
    void initTestCase() { QVERIFY(m_dir.isValid()); }

    // An image overwritten after annotation by another of the same size is left out of the export
    // by name, also when its time is kept as `cp -p`, `rsync -a` and `tar` keep it; annotating
    // again labels it anew; a reviewed one goes back to review.
    void anOverwrittenImageIsLeftOutByName_data()
    {
        QTest::addColumn<bool>("timeKept");
        QTest::newRow("new time") << false;
        QTest::newRow("time kept") << true;
    }
    void anOverwrittenImageIsLeftOutByName()
    {
        QFETCH(bool, timeKept);
        const QString dir = fresh(timeKept ? "overwritten-time-kept" : "overwritten");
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
        struct stat before {};
        QCOMPARE(::stat(QFile::encodeName(third).constData(), &before), 0);
        test::writeBytes(third, replacement);
        if (timeKept) {
            const timespec times[2] = {before.st_atim, before.st_mtim};
            QCOMPARE(::utimensat(AT_FDCWD, QFile::encodeName(third).constData(), times, 0), 0);
        }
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
        store.close();
        // The labels a person gave the old image stay out, even with --include-flagged, until a
        // person looks again.
        const test::CliRun flagged =
            test::runCli({"export", "--project", project, "--include", "all", "--include-flagged",
                          "--split", "0.5,0.5,0", "--out", dir + "/ds3"});
        QVERIFY2((flagged.out + flagged.err).contains("review it again"), qPrintable(flagged.err));
        QDirIterator left(dir + "/ds3/labels", QDir::Files, QDirIterator::Subdirectories);
        while (left.hasNext())
            QVERIFY(!left.next().contains("IMG_0003"));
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
        // Nor is a name that holds U+FFFD taken for it: that would be another file.
        const test::CliRun sibling =
            shell("mkdir \"im$(printf '\\357\\277\\275')\" \"im$(printf '\\377')\" && cp in/ok.jpg "
                  "\"im$(printf '\\357\\277\\275')/\" && $CLI annotate \"im$(printf '\\377')\" "
                  "--project s.mlproj",
                  dir);
        QCOMPARE(sibling.code, 1);
        QVERIFY2(sibling.err.contains("not valid UTF-8"), qPrintable(sibling.err));
        QVERIFY(!QFileInfo::exists(dir + "/s.mlproj")); // nothing imported: no project left
        // A project, an output or a part named so would be another file's name: refused, nothing
        // made.
        const QStringList before = test::filesUnder(dir);
        for (const char *command :
             {"$CLI annotate in/ok.jpg --project \"$(printf 'p\\376.mlproj')\"",
              "$CLI export --project p.mlproj --include all --out \"$(printf 'ex\\377')\"",
              "$CLI merge \"$(printf 'pa\\377.mlproj')\" --project m.mlproj"}) {
            const test::CliRun refused = shell(QString::fromLatin1(command), dir);
            QCOMPARE(refused.code, 2);
            QVERIFY2(refused.err.contains("not valid UTF-8"), qPrintable(refused.err));
        }
        QCOMPARE(test::filesUnder(dir), before);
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

    // A replacement of other proportions with the stored size and time is caught by its content.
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
        // `touch -r`: the time as it was, to the nanosecond; only the content can tell now.
        const timespec times[2] = {before.st_atim, before.st_mtim};
        QCOMPARE(::utimensat(AT_FDCWD, QFile::encodeName(victim).constData(), times, 0), 0);
        const test::CliRun out = test::runCli({"export", "--project", project, "--include", "all",
                                               "--split", "0.5,0.5,0", "--out", dir + "/ds"});
        QCOMPARE(out.code, 1);
        QVERIFY2(out.err.contains("f0.bmp") && out.err.contains("same size, other content"),
                 qPrintable(out.err));
    }

    // Another marker set would relabel every frame of a project: refused, nothing changed,
    // unless --relabel asks for it; the same set given again changes nothing.
    void anotherMarkerSetRelabelsOnlyWhenAsked()
    {
        const QString dir = fresh("markerset");
        QDir().mkpath(dir + "/in");
        for (int i = 0; i < 2; ++i)
            test::writeBytes(
                QStringLiteral("%1/in/f%2.png").arg(dir).arg(i),
                test::encode(test::imageWithMarker(101 + i, 80, 40, 40, 320, 200), ".png"));
        test::writeBytes(dir + "/more.png",
                         test::encode(test::imageWithMarker(103, 80, 40, 40, 320, 200), ".png"));
        const QString project = dir + "/p.mlproj";
        QCOMPARE(test::runCli({"annotate", dir + "/in", "--project", project}).code, 0);
        auto labels = [&] {
            ProjectStore store;
            store.open(project, ProjectStore::OpenMode::ReadOnly, nullptr);
            return store.counts().labels;
        };
        QCOMPARE(labels(), 2);
        const test::CliRun refused = test::runCli(
            {"annotate", dir + "/more.png", "--dictionary", "DICT_6X6_250", "--project", project});
        QCOMPARE(refused.code, 2);
        QVERIFY2(refused.err.contains("--relabel") && refused.err.contains("p.mlproj"),
                 qPrintable(refused.err));
        QCOMPARE(labels(), 2);
        QCOMPARE(
            test::runCli({"annotate", dir + "/more.png", "--preset", "rcll", "--project", project})
                .code,
            0);
        QCOMPARE(labels(), 3);
        const test::CliRun relabelled = test::runCli(
            {"annotate", "--dictionary", "DICT_6X6_250", "--relabel", "--project", project});
        QVERIFY2(relabelled.code == 0, qPrintable(relabelled.err));
        QCOMPARE(labels(), 0); // the markers are of DICT_ARUCO_ORIGINAL
    }

    // An output folder whose name is too long for the file system is said in words.
    void anOutputNameTooLongIsSaidInWords()
    {
        const QString dir = fresh("longout");
        QDir().mkpath(dir + "/in");
        test::writeBytes(dir + "/in/a.png",
                         test::encode(test::imageWithMarker(101, 80, 40, 40, 320, 200), ".png"));
        QCOMPARE(test::runCli({"annotate", dir + "/in", "--project", dir + "/p.mlproj"}).code, 0);
        const test::CliRun run =
            test::runCli({"export", "--project", dir + "/p.mlproj", "--include", "all", "--out",
                          dir + u'/' + QString(300, u'x')});
        QCOMPARE(run.code, 1);
        QVERIFY2(run.err.contains("300 bytes, more than the 255"), qPrintable(run.err));
    }

    // An export says which dictionary its IDs are of: imported into a new project it brings its
    // marker set, into a project of another dictionary nothing (the IDs would be other markers).
    void aDatasetKeepsTheDictionaryOfItsIds()
    {
        MARKERLABEL_REQUIRE_ROSBAGS();
        const QString dir = fresh("dictionary");
        const QString source = dir + "/six.mlproj";
        QCOMPARE(
            test::runCli({"annotate", test::rosbagsDir() + "/r2_mcap_jpeg_png_zstd", // two cameras
                          "--dictionary", "DICT_6X6_250", "--project", source})
                .code,
            0);
        const test::CliRun exported =
            test::runCli({"export", "--project", source, "--include", "all", "--include-flagged",
                          "--split", "0.5,0.5,0", "--out", dir + "/ds"});
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
        const test::CliRun fresh =
            test::runCli({"import-yolo", dir + "/ds", "--project", dir + "/new.mlproj"});
        QVERIFY2(fresh.code == 0, qPrintable(fresh.err));
        {
            ProjectStore store;
            QVERIFY(store.open(dir + "/new.mlproj", ProjectStore::OpenMode::ReadOnly, nullptr));
            QCOMPARE(store.markerSet()->dictionary(), QStringLiteral("DICT_6X6_250"));
            QVERIFY(store.counts().labels > 0);
        }
        QCOMPARE(test::runCli({"annotate", test::rosbagsDir() + "/r2_mono8_lz4.mcap",
                               "--dictionary", "DICT_4X4_50", "--project", dir + "/four.mlproj"})
                     .code,
                 0);
        const auto labelsOf = [](const QString &project) {
            ProjectStore store;
            store.open(project, ProjectStore::OpenMode::ReadOnly, nullptr);
            return store.counts().labels;
        };
        const int before = labelsOf(dir + "/four.mlproj");
        const test::CliRun other =
            test::runCli({"import-yolo", dir + "/ds", "--project", dir + "/four.mlproj"});
        QCOMPARE(other.code, 1);
        QVERIFY2(other.err.contains("exported for DICT_6X6_250"), qPrintable(other.err));
        QCOMPARE(labelsOf(dir + "/four.mlproj"), before);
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

QTEST_GUILESS_MAIN(TestHostileFiles)
#include "tst_hostilefiles.moc"
