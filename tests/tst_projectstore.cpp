#include "project/projectstore.h"
#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

#include <algorithm>

using namespace markerlabel;

namespace {
QByteArray readAll(const QString &path)
{
    QFile f(path);
    f.open(QIODevice::ReadOnly);
    return f.readAll();
}

// `part`, closed, merged into a new project `merged` that `whole` opens.
bool mergeIntoNewProject(ProjectStore &part, const QString &merged, ProjectStore &whole,
                         QString *error)
{
    const QString partFile = part.filePath();
    part.close();
    MergeSummary summary;
    return whole.open(merged, ProjectStore::OpenMode::CreateIfMissing, error) &&
           whole.mergeFrom(partFile, &summary, error);
}
} // namespace

class TestProjectStore : public QObject
{
    Q_OBJECT
private slots:
    // Typed settings: the marker set with its default, the detector configuration as stored.
    void markerSetAndDetectorSettings()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("p.mlproj");
        {
            ProjectStore store;
            QVERIFY(store.open(file, ProjectStore::OpenMode::CreateIfMissing, nullptr));
            QVERIFY(!store.markerSet());
            QCOMPARE(store.markerSetOrDefault().whitelist(),
                     MarkerSet::preset("rcll")->whitelist());
            QVERIFY(!store.detectorConfig());
            QVERIFY(!store.detectorRecord());
            DetectorConfig config;
            config.markers = MarkerSet::fromIds("DICT_6X6_250", {1, 2, 3});
            config.params.plain.minMarkerSide = 14;
            config.passes = "default";
            QVERIFY(store.setMarkerSet(config.markers));
            QVERIFY(store.setDetectorConfig(config));
        }
        ProjectStore store;
        QVERIFY(store.open(file, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.markerSetOrDefault().whitelist(), (QList<int>{1, 2, 3}));
        const std::optional<DetectorConfig> config = store.detectorConfig();
        QVERIFY(config);
        QCOMPARE(config->params.plain.minMarkerSide, 14);
        QCOMPARE(config->passes, QStringLiteral("default"));
        QCOMPARE(config->markers.dictionary(), QStringLiteral("DICT_6X6_250"));
        QVERIFY(store.detectorRecord()->value("opencv").toString().startsWith(
            "4.")); // the run's OpenCV
        // A damaged setting reads as none, not as a half configuration.
        QVERIFY(store.setSetting("detector", "{not json"));
        QVERIFY(!store.detectorConfig());
    }

    void createWriteReopen()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("p.mlproj");
        qint64 frameId = 0;
        {
            ProjectStore store;
            QString error;
            QVERIFY2(store.open(file, ProjectStore::OpenMode::CreateIfMissing, &error),
                     qPrintable(error));
            QVERIFY(store.setMarkerSet(*MarkerSet::preset("rcll")));
            QCOMPARE(store.addFrames({{dir.filePath("images/a.jpg"), "a.jpg", "", -1},
                                      {dir.filePath("images/b.jpg"), "b.jpg", "", -1}}),
                     2);
            QCOMPARE(store.addFrames({{dir.filePath("images/a.jpg"), "a.jpg", "", -1}}),
                     0); // no duplicates
            frameId = store.frames().first().id;
            QVERIFY(store.saveDetection(test::detectionWithLabel(frameId, 101)));
        }
        ProjectStore store;
        QVERIFY(store.open(file, ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(store.frameCount(), 2);
        const Frame f = *store.frame(frameId);
        QCOMPARE(f.path, QStringLiteral("images/a.jpg")); // relative to the project
        QCOMPARE(f.detectState, DetectState::Done);
        QCOMPARE(f.sharpness, 123.5);
        QCOMPARE(f.flags, (QStringList{"needs_review", "low_sharpness"}));
        QCOMPARE(f.labelCount, 1);
        const QList<Label> labels = store.labels(frameId);
        QCOMPARE(labels.size(), 1);
        QCOMPARE(labels[0].markerId, 101);
        QCOMPARE(labels[0].corners[2], QPointF(48, 52));
        QCOMPARE(labels[0].source, LabelSource::Aruco);
        QCOMPARE(labels[0].status, LabelStatus::Auto);
        QVERIFY(!labels[0].createdAt.isEmpty());
        QCOMPARE(store.markerSet()->classes().size(), 28);
        QVERIFY(store.integrityCheck());
        QCOMPARE(store.counts().needsReview, 1);
    }

    void pathsStayValidWhenTheFolderMoves()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("old/images"));
        {
            ProjectStore store;
            QVERIFY(store.open(dir.filePath("old/p.mlproj"),
                               ProjectStore::OpenMode::CreateIfMissing, nullptr));
            store.addFrames({{dir.filePath("old/images/x.jpg"), "x.jpg", "", -1}});
        }
        QVERIFY(QDir().rename(dir.filePath("old"), dir.filePath("new")));
        ProjectStore store;
        QVERIFY(store.open(dir.filePath("new/p.mlproj"), ProjectStore::OpenMode::OpenExisting,
                           nullptr));
        QCOMPARE(store.absolutePath(store.frames().first().path), dir.filePath("new/images/x.jpg"));
    }

    void redetectionKeepsHumanLabels()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames(
            {{dir.filePath("a.jpg"), "a.jpg", "", -1}, {dir.filePath("b.jpg"), "b.jpg", "", -1}});
        const QList<Frame> frames = store.frames();
        QVERIFY(store.saveDetection(test::detectionWithLabel(frames[0].id, 101)));
        QVERIFY(store.saveDetection(test::detectionWithLabel(frames[1].id, 102)));
        QVERIFY(store.setReviewState(frames[1].id, ReviewState::Reviewed));
        // Only untouched frames are offered for re-annotation, and a second save replaces, not
        // adds.
        const QList<Frame> again = store.framesToAnnotate(true);
        QCOMPARE(again.size(), 1);
        QCOMPARE(again[0].id, frames[0].id);
        QVERIFY(store.framesToAnnotate(false).isEmpty());
        QVERIFY(store.saveDetection(test::detectionWithLabel(frames[0].id, 103)));
        QCOMPARE(store.labels(frames[0].id).size(), 1);
        QCOMPARE(store.labels(frames[0].id)[0].markerId, 103);
    }

    // v7 -> v8: where a flag's evidence lies is stored with the detection, replaced by the next
    // one, kept through a merge of shards; a project of v7 opens with none.
    void reviewHintsAreStoredAndReplaced()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("v7.mlproj");
        QString error;
        QVERIFY2(test::writeOldProject(
                     file, 7,
                     {"INSERT INTO frames(id, path, display_name) VALUES(4, 'a.jpg', 'a.jpg')"},
                     &error),
                 qPrintable(error));
        ProjectStore store;
        QVERIFY2(store.open(file, ProjectStore::OpenMode::OpenExisting, &error), qPrintable(error));
        QVERIFY(store.reviewHints(4).isEmpty());
        FrameDetection d = test::detectionWithLabel(4, 101);
        const ReviewHint cut{
            "marker_cut",
            {QPointF(600, 100), QPointF(700, 98), QPointF(702, 200), QPointF(601, 203)}};
        const ReviewHint unread{
            "rejected_candidates",
            {QPointF(1.5, 2.25), QPointF(20, 2), QPointF(21, 22), QPointF(1, 21.75)}};
        d.hints = {cut, unread};
        QVERIFY(store.saveDetection(d));
        QCOMPARE(store.reviewHints(4), d.hints);
        d.hints = {unread};
        QVERIFY(store.saveDetection(d));
        QCOMPARE(store.reviewHints(4), QList<ReviewHint>{unread});

        ProjectStore whole;
        QVERIFY2(mergeIntoNewProject(store, dir.filePath("merged.mlproj"), whole, &error),
                 qPrintable(error));
        QCOMPARE(whole.frames().size(), 1);
        QCOMPARE(whole.reviewHints(whole.frames().first().id), QList<ReviewHint>{unread});
    }

    // A batch is written with statements prepared once and bound again for every frame: each
    // frame must get its own rows, and a second batch replace exactly the detector's rows.
    void aBatchWritesEachFrameItsOwnRows()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames({{dir.filePath("a.jpg"), "a.jpg", "", -1},
                         {dir.filePath("b.jpg"), "b.jpg", "", -1},
                         {dir.filePath("c.jpg"), "c.jpg", "", -1}});
        const QList<Frame> frames = store.frames();
        QCOMPARE(frames.size(), 3);
        const Corners square{QPointF(1, 2), QPointF(30, 2), QPointF(30, 31), QPointF(1, 31)};
        FrameDetection a = test::detectionWithLabel(frames[0].id, 101);
        a.labels.append(test::detectionWithLabel(frames[0].id, 102).labels);
        a.hints = {{"marker_cut", square}};
        FrameDetection b = test::detectionWithLabel(frames[1].id, 0);
        b.labels.clear();
        b.flags = {QStringLiteral("blurred")};
        b.ignored = {{7, square}};
        FrameDetection c = test::detectionWithLabel(frames[2].id, 103);
        c.sharpness = 9.25;
        c.hints = {{"small_marker", square}, {"rejected_candidates", square}};
        QVERIFY2(store.saveDetections({a, b, c}), qPrintable(store.lastError()));

        auto ids = [&](qint64 frameId) {
            QList<int> found;
            for (const Label &l : store.labels(frameId))
                found.append(l.markerId);
            std::sort(found.begin(), found.end());
            return found;
        };
        QCOMPARE(ids(frames[0].id), (QList<int>{101, 102}));
        QCOMPARE(ids(frames[1].id), QList<int>{});
        QCOMPARE(ids(frames[2].id), QList<int>{103});
        QCOMPARE(store.reviewHints(frames[0].id), a.hints);
        QVERIFY(store.reviewHints(frames[1].id).isEmpty());
        QCOMPARE(store.reviewHints(frames[2].id), c.hints);
        QCOMPARE(store.ignoredMarkers(frames[1].id).size(), 1);
        QCOMPARE(store.ignoredMarkers(frames[1].id)[0].markerId, 7);
        QVERIFY(store.ignoredMarkers(frames[0].id).isEmpty());
        QCOMPARE(store.frame(frames[1].id)->flags, b.flags);
        QCOMPARE(store.frame(frames[2].id)->sharpness, 9.25);
        QCOMPARE(store.frame(frames[0].id)->sharpness, 123.5);

        // Again, the other way round: the first frame loses its rows, the last gains some.
        a.labels.clear();
        a.hints.clear();
        c.labels.append(test::detectionWithLabel(frames[2].id, 104).labels);
        QVERIFY2(store.saveDetections({c, a}), qPrintable(store.lastError()));
        QCOMPARE(ids(frames[0].id), QList<int>{});
        QVERIFY(store.reviewHints(frames[0].id).isEmpty());
        QCOMPARE(ids(frames[1].id), QList<int>{});
        QCOMPARE(store.ignoredMarkers(frames[1].id).size(), 1);
        QCOMPARE(ids(frames[2].id), (QList<int>{103, 104}));
        QCOMPARE(store.reviewHints(frames[2].id), c.hints);
    }

    void failedWriteLeavesNothingHalfDone()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames({{dir.filePath("a.jpg"), "a.jpg", "", -1}});
        const qint64 id = store.frames().first().id;
        QVERIFY(store.saveDetection(test::detectionWithLabel(id, 101)));
        // The second detection in the batch names a frame that does not exist: all of it rolls
        // back.
        QVERIFY(!store.saveDetections(
            {test::detectionWithLabel(id, 104), test::detectionWithLabel(id + 99, 105)}));
        QVERIFY(!store.lastError().isEmpty());
        QCOMPARE(store.labels(id).size(), 1);
        QCOMPARE(store.labels(id)[0].markerId, 101);
    }

    void secondOpenerIsRefused()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("p.mlproj");
        ProjectStore first;
        QVERIFY(first.open(file, ProjectStore::OpenMode::CreateIfMissing, nullptr));
        ProjectStore second;
        QString error;
        QVERIFY(!second.open(file, ProjectStore::OpenMode::OpenExisting, &error));
        QVERIFY2(error.contains(QLatin1String("open in another process")), qPrintable(error));
        first.close();
        QVERIFY(second.open(file, ProjectStore::OpenMode::OpenExisting, &error));
    }

    void badFilesAreRefusedAndLeftUnchanged_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("garbage")
            << QByteArray("this is not a database at all, just text\n").repeated(50)
            << "not an SQLite file";
        QTest::newRow("truncated sqlite")
            << QByteArray("SQLite format 3\0", 16) + QByteArray(100, '\x01') << "damaged";
    }
    void badFilesAreRefusedAndLeftUnchanged()
    {
        QFETCH(QByteArray, bytes);
        QFETCH(QString, messagePart);
        QTemporaryDir dir;
        const QString file = dir.filePath("bad.mlproj");
        test::writeBytes(file, bytes);
        ProjectStore store;
        QString error;
        QVERIFY(!store.open(file, ProjectStore::OpenMode::CreateIfMissing, &error));
        QVERIFY2(error.contains(messagePart) && error.contains(file), qPrintable(error));
        QCOMPARE(readAll(file), bytes);
    }

    // A real project cut short (a full disk, a copy interrupted), at several lengths: refused with
    // a message naming it, or, where SQLite still reads it whole, opened sound; never overwritten.
    void realProjectCutShort_data()
    {
        QTest::addColumn<double>("keep");
        for (double keep : {0.1, 0.35, 0.5, 0.75, 0.95})
            QTest::addRow("%d %%", int(keep * 100)) << keep;
    }
    void realProjectCutShort()
    {
        QFETCH(double, keep);
        QTemporaryDir dir;
        const QString file = dir.filePath("cut.mlproj");
        {
            ProjectStore store;
            QVERIFY(store.open(file, ProjectStore::OpenMode::CreateIfMissing, nullptr));
            QList<NewFrame> frames;
            for (int i = 0; i < 3000; ++i)
                frames.append({dir.filePath(QStringLiteral("f%1.jpg").arg(i)),
                               QStringLiteral("f%1.jpg").arg(i), QStringLiteral("g"), i});
            QCOMPARE(store.addFrames(frames), 3000);
        }
        QByteArray bytes = readAll(file);
        QVERIFY(bytes.size() > 8192);
        bytes.truncate(qsizetype(bytes.size() * keep));
        test::writeBytes(file, bytes);
        ProjectStore store;
        QString error;
        if (store.open(file, ProjectStore::OpenMode::OpenExisting, &error)) {
            QVERIFY2(store.integrityCheck(&error), qPrintable(error)); // opened means sound
            store.close();
        } else {
            QVERIFY2(error.contains(file) && error.size() > file.size() + 10, qPrintable(error));
            QCOMPARE(readAll(file), bytes);
        }
    }

    void foreignSqliteIsRefused()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("other.sqlite");
        {
            QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "foreign");
            db.setDatabaseName(file);
            QVERIFY(db.open());
            QSqlQuery(db).exec("CREATE TABLE t(x)");
            db.close();
        }
        QSqlDatabase::removeDatabase("foreign");
        const QByteArray before = readAll(file);
        ProjectStore store;
        QString error;
        QVERIFY(!store.open(file, ProjectStore::OpenMode::OpenExisting, &error));
        QVERIFY2(error.contains(QLatin1String("not a MarkerLabel project")), qPrintable(error));
        QCOMPARE(readAll(file), before);
    }

    void newerSchemaIsRefusedUnchanged()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("future.mlproj");
        {
            ProjectStore store;
            QVERIFY(store.open(file, ProjectStore::OpenMode::CreateIfMissing, nullptr));
        }
        {
            QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "future");
            db.setDatabaseName(file);
            QVERIFY(db.open());
            QSqlQuery(db).exec(
                QStringLiteral("PRAGMA user_version=%1").arg(ProjectStore::kSchemaVersion + 1));
            db.close();
        }
        QSqlDatabase::removeDatabase("future");
        const QByteArray before = readAll(file);
        ProjectStore store;
        QString error;
        QVERIFY(!store.open(file, ProjectStore::OpenMode::OpenExisting, &error));
        QVERIFY2(error.contains(QLatin1String("newer")), qPrintable(error));
        QCOMPARE(readAll(file), before);
    }

    // v5 -> v6 rebuilds the labels table (a CHECK that allows source 'model'): every label keeps
    // its id, fields and times; a model's proposal can be stored after it, with its fields.
    void labelsSurviveTheRebuildForModelProposals()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("v5.mlproj");
        QString error;
        QVERIFY2(test::writeOldProject(
                     file, 5,
                     {"INSERT INTO frames(id, path, display_name, width, height)"
                      " VALUES(3, 'a.jpg', 'a.jpg', 640, 480)",
                      "INSERT INTO labels(id, frame_id, marker_id, class_index, x1, y1, x2, y2,"
                      " x3, y3, x4, y4, box_x, box_y, box_w, box_h, source, status, pass,"
                      " created_at) VALUES(41, 3, 101, 0, 1, 2, 11, 2, 11, 12, 1, 12, 1, 2,"
                      " 10, 10, 'aruco', 'accepted', 'default', '2026-01-01T00:00:00.000Z')"},
                     &error),
                 qPrintable(error));
        ProjectStore store;
        QVERIFY2(store.open(file, ProjectStore::OpenMode::OpenExisting, &error), qPrintable(error));
        const std::optional<Label> kept = store.label(41);
        QVERIFY(kept);
        QCOMPARE(kept->markerId, 101);
        QCOMPARE(kept->status, LabelStatus::Accepted);
        QCOMPARE(kept->pass, QStringLiteral("default"));
        QCOMPARE(kept->createdAt, QStringLiteral("2026-01-01T00:00:00.000Z"));
        QCOMPARE(kept->check, ModelCheck::None);
        Label proposal = *kept;
        proposal.id = 0;
        proposal.source = LabelSource::Model;
        proposal.status = LabelStatus::Suggested;
        proposal.model = QStringLiteral("yolo.onnx");
        proposal.confidence = 0.625;
        proposal.check = ModelCheck::Unverified;
        const qint64 id = store.insertLabel(proposal);
        QVERIFY2(id > 0, qPrintable(store.lastError()));
        const std::optional<Label> back = store.label(id);
        QCOMPARE(back->source, LabelSource::Model);
        QCOMPARE(back->model, QStringLiteral("yolo.onnx"));
        QCOMPARE(back->confidence, 0.625);
        QCOMPARE(back->check, ModelCheck::Unverified);
        QVERIFY(store.integrityCheck());
    }

    // v6 -> v7 adds where a bag's frame came from: older frames have none, a bag's frame keeps
    // bag, topic, exact 64-bit times and frame_id, also through a merge.
    void framesKeepTheirBagOrigin()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("v6.mlproj");
        QString error;
        QVERIFY2(test::writeOldProject(
                     file, 6,
                     {"INSERT INTO frames(id, path, display_name) VALUES(3, 'a.jpg', 'a.jpg')"},
                     &error),
                 qPrintable(error));
        ProjectStore store;
        QVERIFY2(store.open(file, ProjectStore::OpenMode::OpenExisting, &error), qPrintable(error));
        QVERIFY(!store.frames().first().bag);
        NewFrame f;
        f.absolutePath = dir.filePath("b.png");
        f.displayName = "b.png";
        f.bag = BagOrigin{"/bags/run1", "/camera/image_raw", 1700000000123456789,
                          1700000000000000001, "camera_optical_frame"};
        QCOMPARE(store.addFrames({f}), 1);
        const QList<Frame> frames = store.frames();
        QCOMPARE(frames.size(), 2);
        QCOMPARE(frames.last().bag, f.bag);

        ProjectStore whole;
        QVERIFY2(mergeIntoNewProject(store, dir.filePath("merged.mlproj"), whole, &error),
                 qPrintable(error));
        bool found = false;
        for (const Frame &m : whole.frames())
            found = found || m.bag == f.bag;
        QVERIFY(found);
    }

    void olderSchemaMigratesWithBackup()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("old.mlproj");
        QString error;
        QVERIFY2(test::writeOldProject(
                     file, 1, {"INSERT INTO frames(path, display_name) VALUES('a.jpg', 'a.jpg')"},
                     &error),
                 qPrintable(error));
        ProjectStore store;
        QVERIFY2(store.open(file, ProjectStore::OpenMode::OpenExisting, &error), qPrintable(error));
        QCOMPARE(store.frameCount(), 1);
        QVERIFY(QFile::exists(store.migrationBackup()));
        QVERIFY(store.ignoredMarkers(store.frames().first().id).isEmpty()); // v2 table exists
        QVERIFY(store.integrityCheck());
        ProjectStore backup;
        QVERIFY(backup.open(store.migrationBackup(), ProjectStore::OpenMode::OpenExisting, &error));
    }

    void unusableLocations_data()
    {
        QTest::addColumn<QString>("relative");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("missing folder") << "no/such/folder/p.mlproj"
                                        << "does not exist";
        QTest::newRow("file as folder") << "plain.txt/p.mlproj"
                                        << "does not exist";
        QTest::newRow("folder as project") << "."
                                           << "not a file";
    }
    void unusableLocations()
    {
        QFETCH(QString, relative);
        QFETCH(QString, messagePart);
        QTemporaryDir dir;
        test::writeBytes(dir.filePath("plain.txt"), "x");
        ProjectStore store;
        QString error;
        QVERIFY(
            !store.open(dir.filePath(relative), ProjectStore::OpenMode::CreateIfMissing, &error));
        QVERIFY2(error.contains(messagePart), qPrintable(error));
    }

    void readOnlyLocation()
    {
        // /proc refuses new files even to root.
        ProjectStore store;
        QString error;
        QVERIFY(!store.open("/proc/markerlabel-test.mlproj",
                            ProjectStore::OpenMode::CreateIfMissing, &error));
        QVERIFY2(error.contains(QLatin1String("/proc")), qPrintable(error));
    }

    void openExistingDoesNotCreate()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QString error;
        QVERIFY(!store.open(dir.filePath("missing.mlproj"), ProjectStore::OpenMode::OpenExisting,
                            &error));
        QVERIFY(error.contains(QLatin1String("does not exist")));
        QVERIFY(!QFile::exists(dir.filePath("missing.mlproj")));
    }
};

QTEST_GUILESS_MAIN(TestProjectStore)
#include "tst_projectstore.moc"
