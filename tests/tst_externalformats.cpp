// The files other tools rely on, read by those tools: the report validated against its JSON
// Schema (docs/formats/report.schema.json) with Ajv for projects of folders, a video and three
// kinds of bag, an assisted one and a merged one, in both layouts; a script using only Python's
// json opening every frame's image from it; and the Foxglove export of every image bag of
// ../shared/rosbags read back with @mcap/core (Foxglove's MCAP library), its messages checked
// against Foxglove's published schemas, timestamps and polygons against the project.
#include "testsupport.h"

#include "project/projectstore.h"

#include <QCryptographicHash>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

using namespace markerlabel;

namespace {
const QString kClients = QStringLiteral(MARKERLABEL_NODE_CLIENTS);
const QString kSchema = QStringLiteral(MARKERLABEL_REPORT_SCHEMA);

struct Run {
    int code = -1;
    QString out, err;
};
Run run(const QString &program, const QStringList &args, const QString &dir = {})
{
    QProcess p;
    if (!dir.isEmpty())
        p.setWorkingDirectory(dir);
    p.start(program, args);
    if (!p.waitForFinished(300000)) {
        p.kill();
        p.waitForFinished();
        return {-2, {}, QStringLiteral("timed out")};
    }
    return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

QJsonObject readJson(const QString &file)
{
    QFile f(file);
    return f.open(QIODevice::ReadOnly) ? QJsonDocument::fromJson(f.readAll()).object()
                                       : QJsonObject();
}

QJsonObject bagTruth()
{
    return readJson(test::rosbagsDir() + QStringLiteral("/ground_truth.json"))
        .value("bags")
        .toObject();
}
} // namespace

class TestExternalFormats : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString path(const QString &name) const { return m_dir.filePath(name); }

    QStringList reportsOf(const QString &project, const QString &name)
    {
        const QString json = path(name + ".json"), lines = path(name + ".jsonl");
        const test::CliRun a = test::runCli({"report", "--project", project, "--out", json});
        const test::CliRun b =
            test::runCli({"report", "--project", project, "--out", lines, "--format", "jsonl"});
        if (a.code != 0 || b.code != 0)
            qWarning("report failed: %s %s", qPrintable(a.err), qPrintable(b.err));
        return {json, lines};
    }

    // The image bags of ../shared/rosbags (the ones with an image topic).
    QStringList imageBags() const
    {
        QStringList bags;
        const QJsonObject truth = bagTruth();
        for (auto it = truth.begin(); it != truth.end(); ++it)
            if (!it.key().startsWith(QLatin1String("rosbag2_tests")))
                bags << test::rosbagsDir() + u'/' + it.value().toObject().value("path").toString();
        return bags;
    }

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        MARKERLABEL_REQUIRE_ROSBAGS();
        if (!QFileInfo::exists(kClients + "/node_modules/@mcap/core")) {
            if (qEnvironmentVariableIsSet("CI"))
                QFAIL("tests/node/node_modules is missing (scripts/install-deps.sh installs it)");
            QSKIP("the test clients in tests/node are not installed (npm ci --prefix tests/node)");
        }
        // A project of every kind of input: a folder of stills, a video, a rosbag2 MCAP folder,
        // a rosbag2 SQLite file and a ROS 1 bag.
        test::makeDemo(path("demo"));
        cv::VideoWriter video(path("pass.avi").toStdString(),
                              cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(1280, 720));
        QVERIFY(video.isOpened());
        for (const QString &f : QDir(path("demo/sequence_a")).entryList({"*.jpg"}, QDir::Files))
            video.write(cv::imread(path("demo/sequence_a/" + f).toStdString()));
        video.release();
        const QString r = test::rosbagsDir();
        const test::CliRun mixed =
            test::runCli({"annotate", path("demo/stills"), path("pass.avi"),
                          r + "/r2_mcap_jpeg_png_zstd", r + "/r2_jpeg_single.db3",
                          r + "/r1_rgb8_jpeg_uncompressed.bag", "--project", path("mixed.mlproj")});
        QVERIFY2(mixed.code == 0, qPrintable(mixed.err));
        // Assisted: the model's proposals in the report.
        QCOMPARE(
            test::runCli({"annotate", path("demo"), "--project", path("assisted.mlproj")}).code, 0);
        const test::CliRun assisted =
            test::runCli({"assist", "--project", path("assisted.mlproj"), "--model",
                          MARKERLABEL_TEST_DATA "/assist/marker_detector.onnx", "--frames", "all",
                          "--conf", "0.05"});
        QVERIFY2(assisted.code == 0, qPrintable(assisted.err));
        // Merged: two shards.
        for (const char *shard : {"1/2", "2/2"})
            QCOMPARE(test::runCli({"annotate", path("demo/stills"), "--shard", shard, "--project",
                                   path(QStringLiteral("shard%1.mlproj").arg(shard[0]))})
                         .code,
                     0);
        QCOMPARE(test::runCli({"merge", path("shard1.mlproj"), path("shard2.mlproj"), "--project",
                               path("merged.mlproj")})
                     .code,
                 0);
    }

    void reportsValidateAgainstTheirSchema_data()
    {
        QTest::addColumn<QString>("project");
        QTest::newRow("folders, a video and three kinds of bag") << "mixed";
        QTest::newRow("assisted by a model") << "assisted";
        QTest::newRow("merged from shards") << "merged";
    }
    void reportsValidateAgainstTheirSchema()
    {
        QFETCH(QString, project);
        const QStringList reports = reportsOf(path(project + ".mlproj"), project);
        const Run json = run("node", {"validate_json.mjs", kSchema, reports[0]}, kClients);
        QVERIFY2(json.code == 0, qPrintable(json.out + json.err));
        const Run lines =
            run("node", {"validate_json.mjs", kSchema, "--lines", reports[1]}, kClients);
        QVERIFY2(lines.code == 0, qPrintable(lines.out + lines.err));
        // Both layouts hold the same frames.
        const QJsonObject whole = readJson(reports[0]);
        QFile f(reports[1]);
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QList<QByteArray> rows = f.readAll().trimmed().split('\n');
        int images = 0;
        for (const QByteArray &row : rows)
            images += QJsonDocument::fromJson(row).object().contains("image") ? 1 : 0;
        QCOMPARE(images, whole.value("images").toArray().size());
        QVERIFY(QJsonDocument::fromJson(rows.last()).object().contains("summary"));
    }

    // The schema holds what the report promises: without a field, or with one of another type,
    // a report fails it.
    void aReportThatBreaksItsPromisesFailsTheSchema_data()
    {
        QTest::addColumn<QString>("breakage");
        QTest::newRow("an image without its file") << "del r['images'][0]['file']";
        QTest::newRow("a label without its status") << "del r['images'][0]['labels'][0]['status']";
        QTest::newRow("a field nobody promised") << "r['images'][0]['colour'] = 'red'";
        QTest::newRow("a width as text") << "r['images'][0]['width'] = '1280'";
        QTest::newRow("no summary") << "del r['summary']";
        QTest::newRow("a model label without its confidence")
            << "l = [l for i in r['images'] for l in i['labels'] if l['source'] == 'model'][0]; "
               "del l['confidence']";
        QTest::newRow("a model label taken for the detector's")
            << "l = [l for i in r['images'] for l in i['labels'] if l['source'] == 'model'][0]; "
               "l['status'] = 'auto'";
        QTest::newRow("no detector record") << "del r['detector']";
        QTest::newRow("a detector field nobody promised") << "r['detector']['foo'] = 1";
        QTest::newRow("a marker set without its dictionary")
            << "del r['detector']['markers']['dictionary']";
        QTest::newRow("a project that is not absolute") << "r['project'] = 'p.mlproj'";
        QTest::newRow("an absolute file") << "r['images'][0]['file'] = '/etc/passwd'";
        QTest::newRow("an empty file") << "r['images'][0]['file'] = ''";
        QTest::newRow("a negative ID") << "r['images'][0]['labels'][0]['id'] = -1";
        QTest::newRow("a box of negative size")
            << "r['images'][0]['labels'][0]['box'] = [0, 0, -5, -5]";
        QTest::newRow("a flag nobody knows") << "r['images'][0]['flags'].append('looks_odd')";
        QTest::newRow("a count by an ID that is no number")
            << "r['summary']['labels_by_id']['abc'] = 1";
        QTest::newRow("no count of missing images") << "del r['summary']['missing']";
        QTest::newRow("no count of changed images") << "del r['summary']['changed']";
        QTest::newRow("an error of no kind")
            << "r['errors'].append({'file': 'a.jpg', 'error': 'cannot decode'})";
    }
    void aReportThatBreaksItsPromisesFailsTheSchema()
    {
        QFETCH(QString, breakage);
        const QString broken = path("broken.json");
        const Run python =
            run("python3", {"-c", QStringLiteral("import json\nr = json.load(open('%1'))\n%2\n"
                                                 "json.dump(r, open('%3', 'w'))")
                                      .arg(path("assisted.json"), breakage, broken)});
        QVERIFY2(python.code == 0, qPrintable(python.err));
        const Run v = run("node", {"validate_json.mjs", kSchema, broken}, kClients);
        QCOMPARE(v.code, 1);
    }

    // A script that knows only the report and Python's json opens every frame's image, of
    // folders, the video's and every bag's, and finds it the size the report says.
    void aScriptWithOnlyJsonOpensEveryImage()
    {
        const QString script =
            QStringLiteral("import json, os, struct, sys\n"
                           "r = json.load(open(sys.argv[1]))\n"
                           "opened = 0\n"
                           "for i in r['images']:\n"
                           "    with open(os.path.join(r['root'], i['file']), 'rb') as f:\n"
                           "        if len(f.read(16)) == 16: opened += 1\n"
                           "print(opened, len(r['images']))\n");
        const Run python = run("python3", {"-c", script, path("mixed.json")});
        QVERIFY2(python.code == 0, qPrintable(python.err));
        const QStringList counts = python.out.trimmed().split(u' ');
        QCOMPARE(counts.size(), 2);
        QCOMPARE(counts[0], counts[1]);
        const QJsonArray images = readJson(path("mixed.json")).value("images").toArray();
        int bag = 0, video = 0;
        for (const QJsonValue &v : images) {
            const QJsonObject image = v.toObject();
            bag += image.contains("bag") ? 1 : 0;
            video += image.value("display").toString().startsWith("pass.avi/") ? 1 : 0;
        }
        QVERIFY(bag >= 26 && video > 0 && images.size() > bag + video);
    }

    // The schema's flags are the flags the product sets: one added to the code is added there.
    void theSchemaKnowsEveryFlag()
    {
        const QJsonObject schema = readJson(kSchema);
        QStringList listed;
        for (const QJsonValue &v :
             schema.value("$defs").toObject().value("flag").toObject().value("enum").toArray())
            listed << v.toString();
        QStringList set;
        for (const char *f : flag::kAll)
            set << QString::fromLatin1(f);
        listed.sort();
        set.sort();
        QCOMPARE(listed, set);
    }

    // An image whose file is gone since it was annotated, or is another image now, is not listed
    // among the images (each of which opens and is what its labels were read from) but named
    // among the errors, and counted.
    void aFrameWhoseImageIsGoneIsAnErrorNotAnImage()
    {
        const QString dir = path("gone");
        QDir().mkpath(dir + "/in");
        for (int i = 0; i < 3; ++i)
            test::writeBytes(
                QStringLiteral("%1/in/f%2.png").arg(dir).arg(i),
                test::encode(test::imageWithMarker(101 + i, 80, 40, 40, 320, 200), ".png"));
        const QString project = dir + "/p.mlproj";
        QCOMPARE(test::runCli({"annotate", dir + "/in", "--project", project}).code, 0);
        QVERIFY(QFile::remove(dir + "/in/f1.png"));
        for (const bool lines : {false, true}) {
            const QString out = dir + (lines ? "/r.jsonl" : "/r.json");
            QStringList args{"report", "--project", project, "--out", out};
            if (lines)
                args << "--format"
                     << "jsonl";
            const test::CliRun run = test::runCli(args);
            QVERIFY2(run.code == 0, qPrintable(run.err));
            QCOMPARE(test::reportSchemaProblems(out, lines), QString());
        }
        const QJsonObject r = readJson(dir + "/r.json");
        QCOMPARE(r.value("images").toArray().size(), 2);
        for (const QJsonValue &v : r.value("images").toArray())
            QVERIFY(QFileInfo::exists(dir + u'/' + v.toObject().value("file").toString()));
        const QJsonArray errors = r.value("errors").toArray();
        QCOMPARE(errors.size(), 1);
        QVERIFY(errors[0].toObject().value("file").toString().endsWith("in/f1.png"));
        QVERIFY(errors[0].toObject().value("error").toString().contains("gone"));
        QCOMPARE(errors[0].toObject().value("kind").toString(), QStringLiteral("missing"));
        QCOMPARE(r.value("summary").toObject().value("missing").toInt(), 1);
        // Another image under the name of a frame, at another time: an error, not an image.
        QFile::copy(dir + "/in/f2.png", dir + "/in/f1.png");
        {
            QFile replaced(dir + "/in/f1.png");
            QVERIFY(replaced.open(QIODevice::ReadWrite));
            QVERIFY(replaced.setFileTime(QDateTime::currentDateTime().addDays(1),
                                         QFileDevice::FileModificationTime));
        }
        QCOMPARE(test::runCli({"report", "--project", project, "--out", dir + "/r2.json"}).code, 0);
        QCOMPARE(test::reportSchemaProblems(dir + "/r2.json"), QString());
        const QJsonObject changed = readJson(dir + "/r2.json");
        QCOMPARE(changed.value("images").toArray().size(), 2);
        QCOMPARE(changed.value("summary").toObject().value("changed").toInt(), 1);
        QCOMPARE(changed.value("summary").toObject().value("missing").toInt(), 0);
        QVERIFY(changed.value("errors").toArray()[0].toObject().value("error").toString().contains(
            "changed since it was annotated"));
    }

    // A model's proposals say how confident it was, how the detector judged them, and which
    // model (by name and content).
    void modelLabelsCarryConfidenceCheckAndModel()
    {
        QFile model(MARKERLABEL_TEST_DATA "/assist/marker_detector.onnx");
        QVERIFY(model.open(QIODevice::ReadOnly));
        const QString sha256 = QString::fromLatin1(
            QCryptographicHash::hash(model.readAll(), QCryptographicHash::Sha256).toHex());
        int proposals = 0;
        for (const QJsonValue &v : readJson(path("assisted.json")).value("images").toArray())
            for (const QJsonValue &lv : v.toObject().value("labels").toArray()) {
                const QJsonObject l = lv.toObject();
                if (l.value("source").toString() != u"model")
                    continue;
                ++proposals;
                const double confidence = l.value("confidence").toDouble(-1);
                QVERIFY(confidence >= 0.05 && confidence <= 1);
                QVERIFY(QStringList({"verified", "corrected", "unverified"})
                            .contains(l.value("check").toString()));
                QCOMPARE(l.value("model").toObject().value("name").toString(),
                         QStringLiteral("marker_detector.onnx"));
                QCOMPARE(l.value("model").toObject().value("sha256").toString(), sha256);
            }
        QVERIFY(proposals > 0);
    }

    // Every frame of a bag has its message, so Foxglove never keeps the last frame's outlines: one
    // not annotated yet or unreadable has an empty one; one whose stored copy is gone keeps its
    // labels (they were read from the recorded message, which the bag still holds).
    void everyFrameOfABagHasItsMessage()
    {
        const QString project = path("everyframe.mlproj");
        const test::CliRun annotated =
            test::runCli({"annotate", test::rosbagsDir() + "/r2_mono8_lz4.mcap", "--project",
                          project, "--dictionary", "DICT_6X6_250"});
        QVERIFY2(annotated.code == 0, qPrintable(annotated.err));
        QList<Frame> frames;
        {
            ProjectStore store;
            QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
            frames = store.frames();
            QVERIFY(frames.size() >= 4 && frames[2].labelCount > 0);
            QVERIFY(QFile::remove(store.absolutePath(frames[2].path)));
        }
        { // The first frame as an interrupted run leaves it: not annotated yet.
            QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "pending");
            db.setDatabaseName(project);
            QVERIFY(db.open());
            QSqlQuery q(db);
            QVERIFY(
                q.exec(QStringLiteral("DELETE FROM labels WHERE frame_id = %1").arg(frames[0].id)));
            QVERIFY(
                q.exec(QStringLiteral("UPDATE frames SET detect_state = 'pending' WHERE id = %1")
                           .arg(frames[0].id)));
        }
        QSqlDatabase::removeDatabase("pending");
        const QString out = path("everyframe-fox");
        const test::CliRun exported =
            test::runCli({"export", "--project", project, "--format", "foxglove", "--out", out});
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
        const QStringList files = QDir(out).entryList({"*.mcap"}, QDir::Files);
        QCOMPARE(files.size(), 1);
        const Run read = run("node", {"read_mcap.mjs", QDir(out).filePath(files[0])}, kClients);
        QVERIFY2(read.code == 0, qPrintable(read.err));
        QHash<qint64, int> polygonsAt; // record time -> outlines
        for (const QJsonValue &m : QJsonDocument::fromJson(read.out.toUtf8())
                                       .array()[0]
                                       .toObject()
                                       .value("messages")
                                       .toArray())
            polygonsAt.insert(
                m.toObject().value("logTime").toString().toLongLong(),
                int(m.toObject().value("data").toObject().value("points").toArray().size()));
        QCOMPARE(polygonsAt.size(), frames.size());
        QCOMPARE(polygonsAt.value(frames[0].bag->timestampNs, -1), 0);
        QCOMPARE(polygonsAt.value(frames[2].bag->timestampNs, -1), frames[2].labelCount);
    }

    // Every image bag's labels back into a recording Foxglove opens: read with @mcap/core, one
    // annotation message per labelled frame on <topic>/annotations at its record time, stamped
    // with its header stamp, each label's corners as a closed polygon; the schemas Foxglove's.
    void foxgloveExportReadsBackWithMcapCore_data()
    {
        QTest::addColumn<bool>("withImages");
        QTest::newRow("annotations") << false;
        QTest::newRow("annotations and images") << true;
    }
    void foxgloveExportReadsBackWithMcapCore()
    {
        QFETCH(bool, withImages);
        const QString project = path("bags.mlproj");
        if (!QFileInfo::exists(project)) {
            const test::CliRun annotated =
                test::runCli(QStringList{"annotate"} + imageBags() +
                             QStringList{"--project", project, "--dictionary", "DICT_6X6_250",
                                         "--ids", "0-249"});
            QVERIFY2(annotated.code == 0, qPrintable(annotated.err));
            // A person found no marker on one frame: its labels deleted, the frame negative.
            ProjectStore store;
            QVERIFY(store.open(project, ProjectStore::OpenMode::OpenExisting, nullptr));
            const Frame first = store.frames().constFirst();
            for (const Label &l : store.labels(first.id))
                QVERIFY(store.deleteLabel(l.id));
            QVERIFY(store.setReviewState(first.id, ReviewState::Negative));
        }
        const QString out = path(withImages ? "fox-images" : "fox");
        QStringList exportArgs{"export",   "--project", project, "--format",
                               "foxglove", "--out",     out};
        if (withImages)
            exportArgs << "--with-images";
        const test::CliRun exported = test::runCli(exportArgs);
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
        // What the project says: each bag frame, by bag, topic and record time.
        QCOMPARE(test::runCli({"report", "--project", project, "--out", path("bags.json")}).code,
                 0);
        QHash<QString, QJsonObject> expected; // "bag|topic|record ns" -> the image
        for (const QJsonValue &v : readJson(path("bags.json")).value("images").toArray()) {
            const QJsonObject image = v.toObject(), bag = image.value("bag").toObject();
            expected.insert(QStringLiteral("%1|%2|%3")
                                .arg(bag.value("path").toString(), bag.value("topic").toString())
                                .arg(bag.value("timestamp_ns").toInteger()),
                            image);
        }
        QVERIFY(expected.size() >= 90);
        int unlabelled = 0;
        const QStringList files = QDir(out).entryList({"*.mcap"}, QDir::Files);
        QCOMPARE(files.size(), imageBags().size());
        QStringList paths;
        for (const QString &f : files)
            paths << QDir(out).filePath(f);
        const Run read = run("node", QStringList{"read_mcap.mjs"} + paths, kClients);
        QVERIFY2(read.code == 0, qPrintable(read.err));
        int messages = 0, images = 0;
        for (const QJsonValue &fv : QJsonDocument::fromJson(read.out.toUtf8()).array()) {
            const QJsonObject file = fv.toObject();
            QVERIFY(file.value("library").toString().startsWith("MarkerLabel"));
            QCOMPARE(file.value("streamedMessages").toInt(),
                     file.value("messages").toArray().size());
            QHash<QString, QString> imageTopicOf;
            for (const QJsonValue &cv : file.value("channels").toArray()) {
                const QJsonObject c = cv.toObject();
                QCOMPARE(c.value("messageEncoding").toString(), QStringLiteral("json"));
                QCOMPARE(c.value("schemaEncoding").toString(), QStringLiteral("jsonschema"));
                QVERIFY2(c.value("schemaMatchesPublished").toBool(),
                         qPrintable(c.value("topic").toString()));
                const QString imageTopic =
                    c.value("metadata").toObject().value("markerlabel.image_topic").toString();
                if (c.value("schemaName").toString() == u"foxglove.ImageAnnotations")
                    QCOMPARE(c.value("topic").toString(), imageTopic + "/annotations");
                else // beside the recording's topic: opened together, each topic one schema
                    QCOMPARE(c.value("topic").toString(), imageTopic + "/markerlabel_frames");
                imageTopicOf.insert(
                    c.value("topic").toString(),
                    c.value("metadata").toObject().value("markerlabel.bag").toString() + u'|' +
                        imageTopic);
            }
            for (const QJsonValue &mv : file.value("messages").toArray()) {
                const QJsonObject m = mv.toObject();
                QVERIFY2(m.value("errors").toArray().isEmpty(),
                         qPrintable(QJsonDocument(m.value("errors").toArray()).toJson()));
                const QString key = imageTopicOf.value(m.value("topic").toString()) + u'|' +
                                    m.value("logTime").toString();
                QVERIFY2(expected.contains(key), qPrintable(key));
                const QJsonObject image = expected.value(key);
                const qint64 stampNs = image.value("bag").toObject().value("stamp_ns").toInteger();
                const QJsonObject data = m.value("data").toObject();
                const QJsonObject stamp = data.value("timestamp").toObject();
                QCOMPARE(stamp.value("sec").toInteger() * 1'000'000'000 +
                             stamp.value("nsec").toInteger(),
                         stampNs);
                if (data.contains("format")) { // an image message
                    ++images;
                    continue;
                }
                ++messages;
                const QJsonArray labels = image.value("labels").toArray();
                const QJsonArray polygons = data.value("points").toArray();
                QCOMPARE(polygons.size(), labels.size());
                unlabelled += labels.isEmpty() ? 1 : 0; // an empty message clears the outlines
                for (int i = 0; i < labels.size(); ++i) {
                    const QJsonObject polygon = polygons[i].toObject();
                    QCOMPARE(polygon.value("type").toInt(), 2); // LINE_LOOP
                    const QJsonArray corners = labels[i].toObject().value("corners").toArray();
                    const QJsonArray points = polygon.value("points").toArray();
                    QCOMPARE(points.size(), 4);
                    // Foxglove's origin is the top left pixel's corner, the report's its centre.
                    for (int k = 0; k < 4; ++k) {
                        QCOMPARE(points[k].toObject().value("x").toDouble(),
                                 corners[k].toArray()[0].toDouble() + 0.5);
                        QCOMPARE(points[k].toObject().value("y").toDouble(),
                                 corners[k].toArray()[1].toDouble() + 0.5);
                    }
                    QVERIFY(
                        data.value("texts")
                            .toArray()[i]
                            .toObject()
                            .value("text")
                            .toString()
                            .startsWith(QString::number(labels[i].toObject().value("id").toInt())));
                }
            }
        }
        QCOMPARE(messages, expected.size()); // one per frame, none twice
        QVERIFY(unlabelled >= 1);
        QCOMPARE(images, withImages ? messages : 0);
    }
};

QTEST_GUILESS_MAIN(TestExternalFormats)
#include "tst_externalformats.moc"
