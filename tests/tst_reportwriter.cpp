#include "project/reportwriter.h"
#include "testsupport.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestReportWriter : public QObject
{
    Q_OBJECT
private slots:
    // A bag's frame names its bag, topic, record time and header stamp (exact 64-bit integers)
    // and frame_id; a frame from a folder has no "bag".
    void namesTheBagAFrameCameFrom()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        NewFrame fromBag{dir.filePath("f/1.png"), "run/camera @ 0.000 s", "bag:/b|/camera", 1};
        fromBag.bag = BagOrigin{"/b", "/camera", 1700000000123456789, 1700000000123456001, "cam"};
        const NewFrame still{dir.filePath("a.jpg"), "a.jpg", "", -1};
        QDir().mkpath(dir.filePath("f"));
        for (const NewFrame &f : {fromBag, still}) // a report lists only images that are there
            test::writeBytes(f.absolutePath, "an image");
        QCOMPARE(store.addFrames({fromBag, still}), 2);
        QList<FrameDetection> done;
        for (const Frame &f : store.frames()) {
            FrameDetection d;
            d.frameId = f.id;
            d.ok = true;
            d.width = 320;
            d.height = 240;
            done << d;
        }
        QVERIFY(store.saveDetections(done));
        const QString file = dir.filePath("r.json");
        QString error;
        QVERIFY2(ReportWriter::write(ReportWriter::build(store), file, &error), qPrintable(error));
        QFile json(file);
        QVERIFY(json.open(QIODevice::ReadOnly));
        const QByteArray text = json.readAll();
        QVERIFY2(text.contains("\"timestamp_ns\": 1700000000123456789"), text.constData());
        QVERIFY(text.contains("\"stamp_ns\": 1700000000123456001"));
        const QJsonArray images = QJsonDocument::fromJson(text).object().value("images").toArray();
        QCOMPARE(images.size(), 2);
        const QJsonObject bag = images[0].toObject().value("bag").toObject();
        QCOMPARE(bag.value("path").toString(), QString("/b"));
        QCOMPARE(bag.value("topic").toString(), QString("/camera"));
        QCOMPARE(bag.value("frame_id").toString(), QString("cam"));
        QVERIFY(!images[1].toObject().contains("bag"));
    }

    void followsTheCliContract()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QVERIFY(store.setMarkerSet(*MarkerSet::preset("rcll")));
        QDir().mkpath(dir.filePath("in"));
        test::writeBytes(dir.filePath("in/a.jpg"), "an image");
        store.addFrames({{dir.filePath("in/a.jpg"), "in/a.jpg", "", -1},
                         {dir.filePath("in/b.jpg"), "in/b.jpg", "", -1},
                         {dir.filePath("in/c.jpg"), "in/c.jpg", "", -1}});
        const QList<Frame> frames = store.frames();
        FrameDetection good;
        good.frameId = frames[0].id;
        good.ok = true;
        good.width = 1280;
        good.height = 720;
        good.sharpness = 88;
        Label l;
        l.markerId = 101;
        l.classIndex = 0;
        l.corners = {QPointF(100, 100), QPointF(200, 100), QPointF(200, 200), QPointF(100, 200)};
        l.box = boundingBox(l.corners);
        l.pass = "default";
        good.labels = {l};
        good.ignored = {{7, l.corners}};
        good.hints = {
            {"marker_cut",
             {QPointF(1200, 650), QPointF(1300, 650), QPointF(1300, 750), QPointF(1200, 750)}}};
        good.flags = {"ignored_marker"};
        FrameDetection bad;
        bad.frameId = frames[1].id;
        bad.error = "empty file (0 bytes)";
        QVERIFY(store.saveDetections({good, bad}));

        const QJsonObject report =
            ReportWriter::build(store, {{"/x/missing.jpg", "does not exist"}});
        const QJsonArray images = report.value("images").toArray();
        QCOMPARE(images.size(),
                 1); // the failed frame is an error, the pending one is not annotated
        const QJsonObject image = images[0].toObject();
        QCOMPARE(image.value("file").toString(), QStringLiteral("in/a.jpg"));
        QCOMPARE(image.value("width").toInt(), 1280);
        QCOMPARE(image.value("height").toInt(), 720);
        QCOMPARE(image.value("sharpness").toDouble(), 88.0);
        QCOMPARE(image.value("flags").toArray(), QJsonArray{"ignored_marker"});
        const QJsonObject label = image.value("labels").toArray()[0].toObject();
        QCOMPARE(label.value("id").toInt(), 101);
        QCOMPARE(label.value("class").toInt(), 0);
        QCOMPARE(label.value("name").toString(), QStringLiteral("C-CS1-O"));
        QCOMPARE(label.value("corners").toArray()[2].toArray(), (QJsonArray{200, 200}));
        QCOMPARE(label.value("box").toArray(), (QJsonArray{100, 100, 100, 100}));
        QCOMPARE(label.value("source").toString(), QStringLiteral("aruco"));
        QCOMPARE(label.value("status").toString(), QStringLiteral("auto"));
        QCOMPARE(image.value("ignored").toArray()[0].toObject().value("id").toInt(), 7);
        const QJsonObject hint = image.value("hints").toArray()[0].toObject();
        QCOMPARE(hint.value("reason").toString(), QStringLiteral("marker_cut"));
        QCOMPARE(hint.value("corners").toArray()[3].toArray(), (QJsonArray{1200, 750}));

        const QJsonArray errors = report.value("errors").toArray();
        QCOMPARE(errors.size(), 2);
        QCOMPARE(errors[0].toObject().value("file").toString(), QStringLiteral("/x/missing.jpg"));
        QCOMPARE(errors[1].toObject().value("file").toString(), QStringLiteral("in/b.jpg"));
        QCOMPARE(errors[1].toObject().value("error").toString(),
                 QStringLiteral("empty file (0 bytes)"));

        const QJsonObject summary = report.value("summary").toObject();
        QCOMPARE(summary.value("frames").toInt(), 3);
        QCOMPARE(summary.value("annotated").toInt(), 1);
        QCOMPARE(summary.value("failed").toInt(), 2);
        QCOMPARE(summary.value("pending").toInt(), 1);
        QCOMPARE(summary.value("labels").toInt(), 1);
        QCOMPARE(summary.value("ignored_markers").toInt(), 1);
        QCOMPARE(summary.value("labels_by_id").toObject().value("101").toInt(), 1);

        const QString out = dir.filePath("report.json");
        QString error;
        QVERIFY(ReportWriter::write(report, out, &error));
        QCOMPARE(test::reportSchemaProblems(out), QString());
        const QString lines = dir.filePath("report.jsonl");
        QVERIFY(
            ReportWriter::writeLines(store, {{"/x/missing.jpg", "does not exist"}}, lines, &error));
        QCOMPARE(test::reportSchemaProblems(lines, true), QString());
        QFile file(out);
        QVERIFY(file.open(QIODevice::ReadOnly));
        QCOMPARE(QJsonDocument::fromJson(file.readAll()).object(), report);
        QVERIFY(!ReportWriter::write(report, dir.filePath("no/such/dir/r.json"), &error));
        QVERIFY(error.contains("no/such/dir/r.json"));
    }
};

QTEST_GUILESS_MAIN(TestReportWriter)
#include "tst_reportwriter.moc"
