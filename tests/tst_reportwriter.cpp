#include "project/reportwriter.h"
#include "testsupport.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestReportWriter : public QObject
{
    Q_OBJECT
private slots:
    void followsTheCliContract()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QVERIFY(store.setMarkerSet(*MarkerSet::preset("rcll")));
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
        QFile file(out);
        QVERIFY(file.open(QIODevice::ReadOnly));
        QCOMPARE(QJsonDocument::fromJson(file.readAll()).object(), report);
        QVERIFY(!ReportWriter::write(report, dir.filePath("no/such/dir/r.json"), &error));
        QVERIFY(error.contains("no/such/dir/r.json"));
    }
};

QTEST_GUILESS_MAIN(TestReportWriter)
#include "tst_reportwriter.moc"
