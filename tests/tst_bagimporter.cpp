// Bags written by the ROS ecosystem's own libraries, imported: every storage, compression and
// encoding with its origin, the ground truth's markers, topics, times and shards.
#include "bagimporterfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestBagImporter : public QObject, protected BagImporterFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    void importsEveryBagWithItsOrigin_data()
    {
        QTest::addColumn<QString>("name");
        for (const char *name :
             {"r2_mcap_rgb8_uncompressed", "r2_mcap_bgr8_zstd", "r2_mono8_lz4",
              "r2_mcap_bgra8_zstd", "r2_mcap_bayer_rggb8_lz4", "r2_mcap_mono16_zstd",
              "r2_mcap_rgb8_rowpad_lz4", "r2_mcap_jpeg_png_zstd", "r2_mcap_split_uncompressed",
              "r2_mcap_multitopic_zstd", "r2_db3_jazzy_bgr8_png", "r2_db3_humble_mono16be",
              "r2_jpeg_single", "r1_rgb8_jpeg_uncompressed", "r1_mono8_bayer_bz2"})
            QTest::newRow(name) << QString(name);
    }
    void importsEveryBagWithItsOrigin()
    {
        QFETCH(QString, name);
        const QJsonObject truth = bagTruth(name);
        ProjectStore store;
        QVERIFY(store.open(newProjectPath(), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const ImportOutcome outcome = importInto(store, {bagPath(name)});
        QVERIFY2(outcome.result.problems.isEmpty(),
                 qPrintable(outcome.result.problems.value(0).message));
        const QList<Frame> frames = store.frames();
        int expected = 0;
        const QJsonObject topics = truth.value("topics").toObject();
        for (auto t = topics.begin(); t != topics.end(); ++t) {
            const QJsonArray truthFrames = t.value().toObject().value("frames").toArray();
            expected += int(truthFrames.size());
            QList<Frame> ofTopic;
            for (const Frame &f : frames)
                if (f.bag && f.bag->topic == t.key())
                    ofTopic << f;
            QCOMPARE(ofTopic.size(), truthFrames.size());
            for (int i = 0; i < ofTopic.size(); ++i) { // in time order, as the store lists them
                const QJsonObject tf = truthFrames[i].toObject();
                const BagOrigin &origin = *ofTopic[i].bag;
                QCOMPARE(origin.bagPath, QFileInfo(bagPath(name)).canonicalFilePath());
                QCOMPARE(origin.timestampNs, tf.value("timestamp_ns").toInteger());
                QCOMPARE(origin.stampNs, tf.value("header_stamp_ns").toInteger());
                QCOMPARE(origin.frameId, tf.value("frame_id").toString());
                const QString file = store.absolutePath(ofTopic[i].path);
                if (tf.contains("format")) // a CompressedImage: byte for byte
                    QCOMPARE(sha1(readAll(file)), tf.value("sha1_data").toString().toLatin1());
                else // a raw Image: lossless
                    QCOMPARE(bgr8Hash(file), tf.value("sha1_bgr8").toString().toLatin1());
            }
        }
        QCOMPARE(frames.size(), expected);
        QCOMPARE(outcome.added, expected);

        // Again: nothing twice, nothing rewritten.
        const ImportOutcome again = importInto(store, {bagPath(name)});
        QCOMPARE(again.added, 0);
        QCOMPARE(store.frameCount(), expected);
    }

    void labelsTheMarkersOfTheGroundTruth_data()
    {
        importsEveryBagWithItsOrigin_data(); // every bag with images
    }
    void labelsTheMarkersOfTheGroundTruth()
    {
        QFETCH(QString, name);
        ProjectStore store;
        QVERIFY(store.open(newProjectPath(), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        DetectorConfig config;
        config.markers = MarkerSet::fromIds("DICT_6X6_250", allMarkerIds("DICT_6X6_250"));
        AnnotatePipelineOptions options;
        options.inputs = {bagPath(name)};
        AnnotatePipeline job(&store, FrameDetector::create(config, nullptr), options);
        QVERIFY(test::runToEnd(job));
        QVERIFY(!job.hasFailed());
        const QJsonObject topics = bagTruth(name).value("topics").toObject();
        int checked = 0;
        for (const Frame &f : store.frames()) {
            const QJsonArray truthFrames =
                topics.value(f.bag->topic).toObject().value("frames").toArray();
            QJsonObject tf;
            for (const QJsonValue &v : truthFrames)
                if (v.toObject().value("timestamp_ns").toInteger() == f.bag->timestampNs)
                    tf = v.toObject();
            QList<int> expected, found;
            for (const QJsonValue &id : tf.value("marker_ids").toArray())
                expected << id.toInt();
            for (const Label &l : store.labels(f.id))
                found << l.markerId;
            std::sort(expected.begin(), expected.end());
            std::sort(found.begin(), found.end());
            QCOMPARE(found, expected);
            ++checked;
        }
        QVERIFY(checked >= 6);
        // Frames of a topic are one sequence: continuous in time and in picture.
        QVERIFY(store.frames().first().sequenceId > 0);
    }

    void choosesTopicsAndTime_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QStringList>("topics");
        QTest::addColumn<int>("every");
        QTest::addColumn<double>("start"); // < 0: not set
        QTest::addColumn<double>("end");
        QTest::addColumn<int>("expected");
        const QString split = "r2_mcap_split_uncompressed"; // 10 frames, 0.1 s apart
        QTest::newRow("all") << split << QStringList() << 1 << -1.0 << -1.0 << 10;
        QTest::newRow("every 3") << split << QStringList() << 3 << -1.0 << -1.0 << 4;
        QTest::newRow("from 0.45 s") << split << QStringList() << 1 << 0.45 << -1.0 << 5;
        QTest::newRow("to 0.25 s") << split << QStringList() << 1 << -1.0 << 0.25 << 3;
        QTest::newRow("one topic of two")
            << "r2_mcap_multitopic_zstd" << QStringList{"/camera/left/image_raw"} << 1 << -1.0
            << -1.0 << 6;
        QTest::newRow("ros 1, no metadata, from 0.2 s")
            << "r1_mono8_bayer_bz2" << QStringList{"/camera/image_mono"} << 1 << 0.2 << -1.0 << 4;
    }
    void choosesTopicsAndTime()
    {
        QFETCH(QString, name);
        QFETCH(QStringList, topics);
        QFETCH(int, every);
        QFETCH(double, start);
        QFETCH(double, end);
        QFETCH(int, expected);
        ImportOptions options;
        options.bagTopics = topics;
        options.every = every;
        if (start >= 0)
            options.bagStartSeconds = start;
        if (end >= 0)
            options.bagEndSeconds = end;
        const ImportResult result = importOnly({bagPath(name)}, options);
        QVERIFY2(result.problems.isEmpty(), qPrintable(result.problems.value(0).message));
        QCOMPARE(result.frames.size(), expected);
        for (const NewFrame &f : result.frames)
            QVERIFY(topics.isEmpty() || topics.contains(f.bag->topic));
    }

    void shardsSliceABagByTime()
    {
        const QString bag = bagPath("r2_mcap_split_uncompressed");
        QSet<qint64> seen;
        int total = 0;
        for (int i = 1; i <= 3; ++i) {
            ImportOptions options;
            options.shardIndex = i;
            options.shardCount = 3;
            const ImportResult result = importOnly({bag}, options);
            QVERIFY(!result.frames.isEmpty());
            for (const NewFrame &f : result.frames)
                seen.insert(f.bag->timestampNs);
            total += int(result.frames.size());
        }
        QCOMPARE(total, 10); // every frame in exactly one shard
        QCOMPARE(seen.size(), 10);
    }

    void readsRosbag2FileAndMessageCompression()
    {
        // file mode: the storage file is one zstd stream, metadata.yaml says so.
        const QString source = bagPath("r2_mcap_bgr8_zstd");
        const QString fileMode = m_dir.filePath("file_mode");
        QVERIFY(QDir().mkpath(fileMode));
        const QByteArray mcap = readAll(source + "/r2_mcap_bgr8_zstd_0.mcap");
        QByteArray packed(qsizetype(ZSTD_compressBound(size_t(mcap.size()))), '\0');
        packed.resize(qsizetype(ZSTD_compress(packed.data(), size_t(packed.size()),
                                              mcap.constData(), size_t(mcap.size()), 3)));
        test::writeBytes(fileMode + "/file_mode_0.mcap.zstd", packed);
        QByteArray yaml = readAll(source + "/metadata.yaml");
        yaml.replace("r2_mcap_bgr8_zstd_0.mcap", "file_mode_0.mcap.zstd");
        yaml.replace("compression_format: \"\"", "compression_format: zstd");
        yaml.replace("compression_mode: \"\"", "compression_mode: file");
        test::writeBytes(fileMode + "/metadata.yaml", yaml);
        ImportResult result = importOnly({fileMode});
        QVERIFY2(result.problems.isEmpty(), qPrintable(result.problems.value(0).message));
        QCOMPARE(result.frames.size(), 6);

        // message mode: each message's data is a zstd frame (here in a copy of a .db3 bag).
        const QString messageMode = m_dir.filePath("message_mode");
        QVERIFY(QDir().mkpath(messageMode));
        const QString db = messageMode + "/message_mode_0.db3";
        QVERIFY(QFile::copy(bagPath("r2_jpeg_single"), db));
        QFile::setPermissions(db, QFile::ReadOwner | QFile::WriteOwner);
        {
            QSqlDatabase sql = QSqlDatabase::addDatabase("QSQLITE", "compress");
            sql.setDatabaseName(db);
            QVERIFY(sql.open());
            QSqlQuery q(sql), w(sql);
            QVERIFY(q.exec("SELECT id, data FROM messages"));
            w.prepare("UPDATE messages SET data = ? WHERE id = ?");
            QList<std::pair<qint64, QByteArray>> rows;
            while (q.next())
                rows.append({q.value(0).toLongLong(), q.value(1).toByteArray()});
            for (const auto &[id, data] : rows) {
                QByteArray z(qsizetype(ZSTD_compressBound(size_t(data.size()))), '\0');
                z.resize(qsizetype(ZSTD_compress(z.data(), size_t(z.size()), data.constData(),
                                                 size_t(data.size()), 1)));
                w.addBindValue(z);
                w.addBindValue(id);
                QVERIFY(w.exec());
            }
            sql.close();
        }
        QSqlDatabase::removeDatabase("compress");
        test::writeBytes(
            messageMode + "/metadata.yaml",
            "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: sqlite3\n"
            "  compression_format: zstd\n  compression_mode: message\n"
            "  relative_file_paths:\n    - message_mode_0.db3\n");
        result = importOnly({messageMode});
        QVERIFY2(result.problems.isEmpty(), qPrintable(result.problems.value(0).message));
        QCOMPARE(result.frames.size(), 6);
        QCOMPARE(sha1(readAll(result.frames.first().absolutePath)),
                 bagTruth("r2_jpeg_single")
                     .value("topics")
                     .toObject()
                     .value("/camera/image_raw/compressed")
                     .toObject()
                     .value("frames")
                     .toArray()
                     .first()
                     .toObject()
                     .value("sha1_data")
                     .toString()
                     .toLatin1());
    }

    // Formats ../shared has no bag of: a Foxy SQLite bag (no schema table, no definitions) and a
    // ROS 1 bag with lz4 chunks, each made here from a shared bag's own messages.
    void readsFoxySqliteAndRos1Lz4()
    {
        const QString foxy = m_dir.filePath("foxy.db3");
        {
            QSqlDatabase from = QSqlDatabase::addDatabase("QSQLITE", "from");
            from.setDatabaseName(bagPath("r2_jpeg_single"));
            from.setConnectOptions("QSQLITE_OPEN_READONLY");
            QSqlDatabase to = QSqlDatabase::addDatabase("QSQLITE", "to");
            to.setDatabaseName(foxy);
            QVERIFY(from.open() && to.open());
            QSqlQuery w(to), r(from);
            // The Foxy schema (rosbag2 foxy branch, sqlite_storage.cpp).
            QVERIFY(
                w.exec("CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type "
                       "TEXT NOT NULL, serialization_format TEXT NOT NULL, offered_qos_profiles "
                       "TEXT NOT NULL)"));
            QVERIFY(w.exec("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT "
                           "NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL)"));
            QVERIFY(r.exec("SELECT id, name, type, serialization_format FROM topics"));
            while (r.next()) {
                w.prepare("INSERT INTO topics VALUES(?, ?, ?, ?, '')");
                for (int i = 0; i < 4; ++i)
                    w.addBindValue(r.value(i));
                QVERIFY(w.exec());
            }
            QVERIFY(r.exec("SELECT id, topic_id, timestamp, data FROM messages"));
            while (r.next()) {
                w.prepare("INSERT INTO messages VALUES(?, ?, ?, ?)");
                for (int i = 0; i < 4; ++i)
                    w.addBindValue(r.value(i));
                QVERIFY(w.exec());
            }
            from.close();
            to.close();
        }
        QSqlDatabase::removeDatabase("from");
        QSqlDatabase::removeDatabase("to");
        ImportResult result = importOnly({foxy});
        QVERIFY2(result.problems.isEmpty(), qPrintable(result.problems.value(0).message));
        QCOMPARE(result.frames.size(), 6);

        // ROS 1 with lz4 chunks: the uncompressed bag's chunks, LZ4-framed (as roslz4 writes).
        const QByteArray plain = readAll(bagPath("r1_rgb8_jpeg_uncompressed"));
        QByteArray lz4 = plain.left(13); // "#ROSBAG V2.0\n"
        qsizetype pos = 13;
        int chunks = 0;
        const auto u32At = [&](qsizetype at) {
            quint32 v;
            memcpy(&v, plain.constData() + at, 4);
            return v;
        };
        while (pos + 8 <= plain.size()) {
            const quint32 headerLength = u32At(pos);
            const QByteArray header = plain.mid(pos + 4, headerLength);
            const quint32 dataLength = u32At(pos + 4 + headerLength);
            const QByteArray data = plain.mid(pos + 8 + headerLength, dataLength);
            pos += 8 + headerLength + dataLength;
            if (!header.contains(QByteArray("op=\x05", 4))) {
                if (!header.contains(QByteArray("op=\x03", 4)))
                    continue; // the index section is not needed to read
                lz4 +=
                    plain.mid(pos - 8 - headerLength - dataLength, 8 + headerLength + dataLength);
                continue;
            }
            QByteArray packed(qsizetype(LZ4F_compressFrameBound(size_t(data.size()), nullptr)),
                              '\0');
            packed.resize(
                qsizetype(LZ4F_compressFrame(packed.data(), size_t(packed.size()), data.constData(),
                                             size_t(data.size()), nullptr)));
            QByteArray newHeader = header;
            newHeader.replace(QByteArray("\x10\0\0\0compression=none", 20),
                              QByteArray("\x0f\0\0\0compression=lz4", 19));
            QVERIFY(newHeader.size() == header.size() - 1);
            const auto le = [](quint32 v) {
                return QByteArray(reinterpret_cast<const char *>(&v), 4);
            };
            lz4 += le(quint32(newHeader.size())) + newHeader + le(quint32(packed.size())) + packed;
            ++chunks;
        }
        QVERIFY(chunks >= 1);
        test::writeBytes(m_dir.filePath("lz4.bag"), lz4);
        result = importOnly({m_dir.filePath("lz4.bag")});
        QVERIFY2(result.problems.isEmpty(), qPrintable(result.problems.value(0).message));
        QCOMPARE(result.frames.size(), 12);
    }
};

QTEST_GUILESS_MAIN(TestBagImporter)
#include "tst_bagimporter.moc"
