// Importing ROS bags into a project: every bag of ../shared/rosbags with its frames in time
// order, the origin of each (bag, topic, record time, header stamp, frame_id) in the store,
// compressed frames byte for byte and raw frames pixel for pixel; the markers labelled; nothing
// twice on a re-run; the options (--topic, --every, --start/--end, --shard); rosbag2's file and
// message compression; and damaged bags: each problem named, every frame before it kept, the
// other inputs imported.
#include "bag/decompress.h"
#include "detection/arucoadapter.h"
#include "detection/framedetector.h"
#include "jobs/annotatepipeline.h"
#include "jobs/importjob.h"
#include "testsupport.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <lz4frame.h>
#include <zstd.h>

using namespace markerlabel;

namespace {
QJsonObject bagTruth(const QString &name)
{
    QFile file(test::rosbagsDir() + QStringLiteral("/ground_truth.json"));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QJsonDocument::fromJson(file.readAll())
        .object()
        .value("bags")
        .toObject()
        .value(name)
        .toObject();
}

QString bagPath(const QString &name)
{
    return test::rosbagsDir() + u'/' + bagTruth(name).value("path").toString();
}

QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

QByteArray sha1(const QByteArray &bytes)
{
    return QCryptographicHash::hash(bytes, QCryptographicHash::Sha1).toHex();
}

QByteArray bgr8Hash(const QString &file)
{
    cv::Mat image = cv::imread(file.toStdString(), cv::IMREAD_UNCHANGED);
    if (image.depth() == CV_16U) {
        cv::Mat narrow;
        image.convertTo(narrow, CV_8U, 1.0 / 256.0, -0.5); // >> 8 (values are gray8 * 257)
        image = narrow;
    }
    if (image.channels() == 1)
        cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    image = image.clone();
    return sha1(QByteArray(reinterpret_cast<const char *>(image.data),
                           qsizetype(image.total() * image.elemSize())));
}

// The byte offsets of an MCAP file's top-level chunk records (magic, then records).
QList<qsizetype> chunkOffsets(const QByteArray &mcap)
{
    QList<qsizetype> chunks;
    qsizetype pos = 8;
    while (pos + 9 <= mcap.size()) {
        const quint8 opcode = quint8(mcap[pos]);
        quint64 length = 0;
        memcpy(&length, mcap.constData() + pos + 1, 8);
        if (opcode == 0x06)
            chunks << pos;
        if (opcode == 0x0F || opcode == 0x02)
            break;
        pos += 9 + qsizetype(length);
    }
    return chunks;
}

// Switches every chunk's CRC check off, so a test can change a chunk's bytes.
void clearChunkCrcs(QByteArray &mcap)
{
    for (const qsizetype chunk : chunkOffsets(mcap))
        memset(mcap.data() + chunk + 9 + 24, 0, 4);
}

// Where the summary starts (the footer's first field), i.e. just after the DataEnd record.
qsizetype summaryStart(const QByteArray &mcap)
{
    quint64 start = 0;
    memcpy(&start, mcap.constData() + mcap.size() - 8 - 20, 8);
    return qsizetype(start);
}

} // namespace

class TestBagImporter : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    int m_project = 0;

    QString newProjectPath()
    {
        return m_dir.filePath(QStringLiteral("p%1.mlproj").arg(++m_project));
    }

    ImportOutcome importInto(ProjectStore &store, const QStringList &inputs,
                             ImportOptions options = {})
    {
        ImportJob job(&store, inputs, options);
        if (!test::runToEnd(job))
            return {};
        return job.outcome();
    }

    ImportResult importOnly(const QStringList &inputs, ImportOptions options = {})
    {
        options.framesDir = m_dir.filePath(QStringLiteral("frames%1").arg(++m_project));
        return Importer(options).collect(inputs);
    }

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        MARKERLABEL_REQUIRE_ROSBAGS();
    }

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

    void namesTheDamageAndKeepsWhatCameBefore_data()
    {
        QTest::addColumn<QString>("source"); // a bag file of ../shared/rosbags
        QTest::addColumn<QString>("damage");
        QTest::addColumn<QString>("messagePart");
        QTest::addColumn<int>("minKept");
        QTest::addColumn<int>("maxKept");
        const QString mcap = "r2_mcap_rgb8_uncompressed/r2_mcap_rgb8_uncompressed_0.mcap";
        const QString zstdMcap = "r2_mcap_bgr8_zstd/r2_mcap_bgr8_zstd_0.mcap";
        QTest::newRow("mcap cut off") << mcap << "cut 0.6"
                                      << "cut off at byte" << 1 << 7;
        QTest::newRow("mcap cut after its data") << mcap << "cut data end"
                                                 << "without a footer" << 8 << 8;
        QTest::newRow("ros 1 cut off") << "r1_rgb8_jpeg_uncompressed.bag"
                                       << "cut 0.5"
                                       << "cut off at byte" << 1 << 11;
        QTest::newRow("mcap chunk damaged") << zstdMcap << "flip chunk"
                                            << "chunk at byte" << 0 << 5;
        QTest::newRow("mcap chunk crc wrong") << mcap << "crc"
                                              << "CRC" << 0 << 7;
        QTest::newRow("mcap unknown compression") << zstdMcap << "compression"
                                                  << "compression 'brot'" << 0 << 5;
        QTest::newRow("encoding not supported") << mcap << "encoding"
                                                << "'rgb9' is not supported" << 0 << 0;
        QTest::newRow("definition differs") << mcap << "definition"
                                            << "message definition" << 0 << 0;
        QTest::newRow("ros 1 bz2 chunk damaged") << "r1_mono8_bayer_bz2.bag"
                                                 << "flip ros1"
                                                 << "damaged" << 0 << 11;
        QTest::newRow("db3 damaged") << "r2_jpeg_single.db3"
                                     << "cut 0.5"
                                     << "" << 0 << 5;
        QTest::newRow("not a bag") << "r2_jpeg_single.db3"
                                   << "text"
                                   << "" << 0 << 0;
    }
    void namesTheDamageAndKeepsWhatCameBefore()
    {
        QFETCH(QString, source);
        QFETCH(QString, damage);
        QFETCH(QString, messagePart);
        QFETCH(int, minKept);
        QFETCH(int, maxKept);
        QByteArray bytes = readAll(test::rosbagsDir() + u'/' + source);
        QVERIFY(!bytes.isEmpty());
        if (damage == "cut data end") {
            bytes.truncate(summaryStart(bytes) - 13); // 13: the DataEnd record
        } else if (damage.startsWith("cut ")) {
            bytes.truncate(qsizetype(double(bytes.size()) * damage.mid(4).toDouble()));
        } else if (damage == "flip chunk") { // inside the last chunk's compressed records
            const qsizetype at = chunkOffsets(bytes).constLast() + 9 + 200;
            for (qsizetype i = at; i < at + 16; ++i)
                bytes[i] = char(bytes[i] ^ 0x5A);
        } else if (damage == "flip ros1") {
            for (qsizetype i = bytes.size() / 3; i < bytes.size() / 3 + 64; ++i)
                bytes[i] = char(bytes[i] ^ 0x33);
        } else if (damage == "crc") { // one bit of the last chunk's (uncompressed) records
            const qsizetype at = chunkOffsets(bytes).constLast() + 9 + 400;
            bytes[at] = char(bytes[at] ^ 0x01);
        } else if (damage == "compression") {
            bytes.replace(QByteArray("\x04\0\0\0zstd", 8), QByteArray("\x04\0\0\0brot", 8));
        } else if (damage == "encoding") {
            clearChunkCrcs(bytes);
            bytes.replace(QByteArray("\x05\0\0\0rgb8\0", 9), QByteArray("\x05\0\0\0rgb9\0", 9));
        } else if (damage == "definition") {
            clearChunkCrcs(bytes);
            bytes.replace("uint32 step", "uint32 stop");
        } else if (damage == "text") {
            bytes = "this is not a bag\n";
        }
        const QString damaged = m_dir.filePath(
            QStringLiteral("damaged%1.%2").arg(++m_project).arg(QFileInfo(source).suffix()));
        test::writeBytes(damaged, bytes);
        const QString good = bagPath("r2_mono8_lz4");
        const ImportResult result = importOnly({damaged, good});
        QVERIFY(!result.problems.isEmpty());
        QCOMPARE(result.problems.first().file, QFileInfo(damaged).absoluteFilePath());
        QVERIFY2(result.problems.first().message.contains(messagePart),
                 qPrintable(result.problems.first().message));
        int kept = 0;
        for (const NewFrame &f : result.frames)
            kept += f.bag->bagPath == QFileInfo(damaged).absoluteFilePath() ? 1 : 0;
        QVERIFY2(kept >= minKept && kept <= maxKept, qPrintable(QString::number(kept)));
        const int ofGood =
            int(std::count_if(result.frames.cbegin(), result.frames.cend(), [&](const NewFrame &f) {
                return f.bag->bagPath == QFileInfo(good).absoluteFilePath();
            }));
        QCOMPARE(ofGood, 8);                    // the good bag after it: all of its frames
        for (const NewFrame &f : result.frames) // what was kept is whole
            QVERIFY(!cv::imread(f.absolutePath.toStdString()).empty());
    }

    void namesAMissingTopicAndATopicThatIsNoImage()
    {
        ImportOptions options;
        options.bagTopics = {"/nope", "/chatter", "/camera/left/image_raw"};
        const ImportResult result = importOnly({bagPath("r2_mcap_multitopic_zstd")}, options);
        QCOMPARE(result.frames.size(), 6);
        QString all;
        for (const ImportProblem &p : result.problems)
            all += p.message + '\n';
        QVERIFY2(all.contains("has no topic /nope") &&
                     all.contains("/camera/right/image_raw/compressed"),
                 qPrintable(all));
        QVERIFY2(all.contains("topic /chatter is std_msgs/msg/String"), qPrintable(all));
    }

    // Cancel (the window's button, Ctrl+C in the CLI) while a bag is read: the job ends, what
    // was imported is in the project and whole, and a second run completes the rest.
    void cancelKeepsWhatWasImported()
    {
        ProjectStore store;
        QVERIFY(store.open(newProjectPath(), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const QString bag = bagPath("r2_mcap_rgb8_uncompressed");
        {
            ImportJob job(&store, {bag});
            int reports = 0;
            connect(&job, &Job::progress, &job, [&] {
                if (++reports == 1)
                    job.cancel();
            });
            QVERIFY(test::runToEnd(job));
            QVERIFY(job.isCancelled());
            QVERIFY(reports >= 1);
        }
        const int kept = store.frameCount();
        QVERIFY2(kept < 8, qPrintable(QString::number(kept)));
        for (const Frame &f : store.frames())
            QVERIFY(!cv::imread(store.absolutePath(f.path).toStdString()).empty());
        const ImportOutcome rest = importInto(store, {bag});
        QCOMPARE(rest.added, 8 - kept);
        QCOMPARE(store.frameCount(), 8);
    }

    void aBagInsideAFolderIsNamedNotWalked()
    {
        const QString folder = m_dir.filePath("with_bag");
        QVERIFY(QDir().mkpath(folder));
        QVERIFY(QFile::copy(bagPath("r2_mono8_lz4"), folder + "/run.mcap"));
        const ImportResult result = importOnly({folder});
        QCOMPARE(result.frames.size(), 0);
        QCOMPARE(result.problems.size(), 1);
        QVERIFY(result.problems.first().message.contains("pass it on its own"));
    }
};

QTEST_GUILESS_MAIN(TestBagImporter)
#include "tst_bagimporter.moc"
