// What the store itself refuses and records, whoever writes: a label that would not normalise
// into [0, 1] (from detection, an edit or a row written directly), and the sources an older
// project's frames tell when it is migrated.
#include "project/projectstore.h"
#include "testsupport.h"

#include <QDir>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;
using test::detectionWithLabel;
using test::writeOldProject;

class TestStoreIntegrity : public QObject
{
    Q_OBJECT
private slots:
    // A project from before sources were recorded: its frames tell them (a folder of stills, a
    // video's and a bag's frames folders), so its frames stay inside its sources.
    void anOlderProjectGetsTheSourcesItsFramesTell()
    {
        QTemporaryDir dir;
        const QString file = dir.filePath("old.mlproj");
        QString error;
        QVERIFY2(writeOldProject(
                     file, 8,
                     {"INSERT INTO frames(path, display_name) VALUES('../photos/a.jpg', 'a.jpg')",
                      "INSERT INTO frames(path, display_name, group_key) VALUES("
                      "'old.mlproj.frames/run.mp4-0123456789/frame_000000.jpg', 'f', "
                      "'video:/data/run.mp4')",
                      "INSERT INTO frames(path, display_name, bag, bag_topic) VALUES("
                      "'old.mlproj.frames/bag-0123456789/cam-abcdef/1.png', 'b', '/data/bag', "
                      "'/cam')"},
                     &error),
                 qPrintable(error));
        ProjectStore store;
        QVERIFY2(store.open(file, ProjectStore::OpenMode::OpenExisting, &error), qPrintable(error));
        const QList<Source> sources = store.sources();
        QCOMPARE(sources.size(), 3);
        QCOMPARE(sources[0],
                 (Source{SourceKind::Folder, QDir::cleanPath(dir.filePath("../photos")), {}, {}}));
        QCOMPARE(sources[1].kind, SourceKind::Video);
        QCOMPARE(sources[1].path, QStringLiteral("/data/run.mp4"));
        QCOMPARE(sources[1].framesFolder, dir.filePath("old.mlproj.frames/run.mp4-0123456789"));
        QCOMPARE(sources[2].kind, SourceKind::Bag);
        QCOMPARE(sources[2].framesFolder, dir.filePath("old.mlproj.frames/bag-0123456789"));
        for (const Frame &f : store.frames())
            QVERIFY2(store.isInsideSources(store.absolutePath(f.path), sources),
                     qPrintable(f.path));
        QVERIFY(!store.isInsideSources(dir.filePath("../elsewhere/x.jpg"), sources));
        QVERIFY(!store.isInsideSources(dir.filePath("../photos-other/x.jpg"), sources));
    }

    // A label that would not normalise into [0, 1] never reaches the store, whichever way it
    // comes: on a frame of no size, or wholly outside the image.
    void labelsThatCannotNormaliseAreRefused_data()
    {
        QTest::addColumn<int>("width");
        QTest::addColumn<int>("height");
        QTest::addColumn<double>("x");
        QTest::addColumn<bool>("stored");
        QTest::newRow("inside") << 640 << 480 << 10.0 << true;
        QTest::newRow("cut by the border") << 640 << 480 << 630.0 << true;
        QTest::newRow("frame of no size") << 0 << 0 << 10.0 << false;
        QTest::newRow("frame of negative size") << -1 << 0 << 10.0 << false;
        QTest::newRow("right of the image") << 640 << 480 << 700.0 << false;
        QTest::newRow("infinitely far") << 640 << 480 << 1e300 << false;
    }

    // The same rule on the rows themselves, however they are written: one corner far off, a
    // corner that is text, a label of no area.
    void labelRowsThatCannotNormaliseAreRefused_data()
    {
        QTest::addColumn<QString>("corners"); // x1, y1, ..., y4 as SQL values
        QTest::addColumn<bool>("stored");
        QTest::newRow("inside") << "10, 10, 50, 10, 50, 50, 10, 50" << true;
        QTest::newRow("one corner far off") << "1e300, 10, 50, 10, 50, 50, 10, 50" << false;
        QTest::newRow("one corner minus infinity") << "-9e999, 10, 50, 10, 50, 50, 10, 50" << false;
        QTest::newRow("a corner that is text") << "'x', 10, 50, 10, 50, 50, 10, 50" << false;
        QTest::newRow("no area") << "10, 10, 10, 10, 10, 10, 10, 10" << false;
    }
    void labelRowsThatCannotNormaliseAreRefused()
    {
        QFETCH(QString, corners);
        QFETCH(bool, stored);
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames({{dir.filePath("a.jpg"), "a.jpg", "", -1}});
        QVERIFY(store.saveDetection(detectionWithLabel(store.frames().first().id, 101)));
        store.close();
        QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "rows");
        db.setDatabaseName(dir.filePath("p.mlproj"));
        QVERIFY(db.open());
        QSqlQuery q(db);
        const bool inserted =
            q.exec(QStringLiteral(
                       "INSERT INTO labels(frame_id, marker_id, class_index, x1, y1, x2, y2, x3,"
                       " y3, x4, y4, box_x, box_y, box_w, box_h, source, status)"
                       " SELECT id, 102, 1, %1, 10, 10, 40, 40, 'manual', 'accepted' FROM frames")
                       .arg(corners));
        QCOMPARE(inserted, stored);
        if (!stored)
            QVERIFY2(q.lastError().text().contains("must overlap the image"),
                     qPrintable(q.lastError().text()));
        db.close();
        db = QSqlDatabase();
        QSqlDatabase::removeDatabase("rows");
    }
    void labelsThatCannotNormaliseAreRefused()
    {
        QFETCH(int, width);
        QFETCH(int, height);
        QFETCH(double, x);
        QFETCH(bool, stored);
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames({{dir.filePath("a.jpg"), "a.jpg", "", -1}});
        FrameDetection d = detectionWithLabel(store.frames().first().id, 101);
        d.width = width;
        d.height = height;
        for (QPointF &p : d.labels.first().corners)
            p.rx() += x;
        d.labels.first().box = boundingBox(d.labels.first().corners);
        QCOMPARE(store.saveDetection(d), stored);
        QCOMPARE(store.labels(d.frameId).size(), stored ? 1 : 0);
        if (!stored)
            QVERIFY2(store.lastError().contains("must overlap the image"),
                     qPrintable(store.lastError()));
        if (width > 0) { // a person's edit is held to the same rule
            Label l = d.labels.first();
            l.frameId = d.frameId;
            l.source = LabelSource::Manual;
            if (stored)
                QVERIFY(store.insertLabel(l) > 0);
            else
                QCOMPARE(store.insertLabel(l), 0);
        }
    }
};

QTEST_GUILESS_MAIN(TestStoreIntegrity)
#include "tst_storeintegrity.moc"
