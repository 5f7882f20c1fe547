// RosBag and its readers against bags the ROS ecosystem's own libraries wrote (../shared/rosbags:
// Foxglove's MCAP writer and CDR serializer, rosbag2's SQLite schema, Debian's python3-rosbag),
// compared with their ground_truth.json: frame count, order, record times, header stamps,
// frame_id, stored bytes and decoded pixels.
#include "bag/rosbag.h"
#include "testsupport.h"

#include <QCryptographicHash>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTest>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace markerlabel;

namespace {
QJsonObject groundTruth()
{
    QFile file(test::rosbagsDir() + QStringLiteral("/ground_truth.json"));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QJsonDocument::fromJson(file.readAll()).object();
}

QByteArray sha1(QByteArrayView bytes)
{
    return QCryptographicHash::hash(bytes, QCryptographicHash::Sha1).toHex();
}

// The ground truth's reference decode: contiguous 8-bit BGR (grey copied to three channels,
// 16-bit shifted down by 8).
QByteArray bgr8Hash(cv::Mat image)
{
    if (image.depth() == CV_16U) { // value >> 8 (gray8 * 257 gives gray8 back)
        cv::Mat narrow(image.size(), CV_MAKETYPE(CV_8U, image.channels()));
        const cv::Mat wide = image.reshape(1);
        cv::Mat out = narrow.reshape(1);
        for (int y = 0; y < wide.rows; ++y)
            for (int x = 0; x < wide.cols; ++x)
                out.at<uchar>(y, x) = uchar(wide.at<quint16>(y, x) >> 8);
        image = narrow;
    }
    if (image.channels() == 1)
        cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    else if (image.channels() == 4)
        cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    image = image.clone();
    return sha1(QByteArrayView(reinterpret_cast<const char *>(image.data),
                               qsizetype(image.total() * image.elemSize())));
}

struct ReadTopic {
    QList<qint64> timestamps;
    QList<qint64> stamps;
    QStringList frameIds;
    QList<QByteArray> dataHashes;
    QList<QByteArray> pixelHashes;
    QStringList problems;
};
} // namespace

class TestRosBag : public QObject
{
    Q_OBJECT
private slots:
    void initTestCase() { MARKERLABEL_REQUIRE_ROSBAGS(); }

    void readsEveryBagAsItsGroundTruthSays_data()
    {
        QTest::addColumn<QString>("name");
        const QJsonObject bags = groundTruth().value("bags").toObject();
        QVERIFY(bags.size() >= 17);
        for (auto it = bags.begin(); it != bags.end(); ++it)
            QTest::newRow(qPrintable(it.key())) << it.key();
    }
    void readsEveryBagAsItsGroundTruthSays()
    {
        QFETCH(QString, name);
        const QJsonObject truth = groundTruth().value("bags").toObject().value(name).toObject();
        const QString path = test::rosbagsDir() + u'/' + truth.value("path").toString();
        QVERIFY(RosBag::isBagPath(path));
        QString error;
        const std::optional<RosBag> bag = RosBag::open(path, &error);
        QVERIFY2(bag, qPrintable(error));
        QCOMPARE(bag->files().size(), truth.value("files").toArray().size());

        QHash<QString, ReadTopic> read;
        QHash<QString, qint64> counts;
        const bool ok = bag->read(
            [&](const RosBag::Message &m) {
                ++counts[m.connection.topic];
                const std::optional<RosImageType> type = rosImageTypeOf(m.connection.type);
                if (!type)
                    return true;
                ReadTopic &topic = read[m.connection.topic];
                QString why = checkImageDefinition(m.connection.definition, *type,
                                                   m.connection.serialization);
                const std::optional<RosImageMessage> image =
                    decodeRosImage(m.data, *type, m.connection.serialization, &why);
                if (!image || !why.isEmpty()) {
                    topic.problems << why;
                    return true;
                }
                topic.timestamps << m.timestampNs;
                topic.stamps << image->stampNs;
                topic.frameIds << image->frameId;
                topic.dataHashes << sha1(image->data);
                if (*type == RosImageType::Raw) {
                    const cv::Mat pixels = rawImageToMat(*image, &why, 100000000);
                    topic.pixelHashes << (pixels.empty() ? why.toUtf8() : bgr8Hash(pixels));
                } else {
                    const cv::Mat raw(1, int(image->data.size()), CV_8U,
                                      const_cast<char *>(image->data.data()));
                    topic.pixelHashes << bgr8Hash(cv::imdecode(raw, cv::IMREAD_UNCHANGED));
                }
                return true;
            },
            &error);
        QVERIFY2(ok, qPrintable(error));

        const QJsonObject topics = truth.value("topics").toObject();
        QCOMPARE(counts.size(), topics.size());
        for (auto t = topics.begin(); t != topics.end(); ++t) {
            const QJsonObject topic = t.value().toObject();
            QCOMPARE(counts.value(t.key()), topic.value("message_count").toInteger());
            if (!topic.value("image").toBool())
                continue;
            const ReadTopic &got = read.value(t.key());
            QVERIFY2(got.problems.isEmpty(), qPrintable(got.problems.join("; ")));
            const QJsonArray frames = topic.value("frames").toArray();
            QCOMPARE(got.timestamps.size(), frames.size());
            for (int i = 0; i < frames.size(); ++i) {
                const QJsonObject f = frames[i].toObject();
                QCOMPARE(got.timestamps[i], f.value("timestamp_ns").toInteger());
                QCOMPARE(got.stamps[i], f.value("header_stamp_ns").toInteger());
                QCOMPARE(got.frameIds[i], f.value("frame_id").toString());
                QCOMPARE(got.dataHashes[i], f.value("sha1_data").toString().toLatin1());
                if (!f.value("sha1_bgr8").isNull())
                    QCOMPARE(got.pixelHashes[i], f.value("sha1_bgr8").toString().toLatin1());
            }
        }
    }

    void listsTopicsWithCountsEncodingAndSize()
    {
        QString error;
        const std::optional<RosBag> bag =
            RosBag::open(test::rosbagsDir() + "/r2_mcap_multitopic_zstd", &error);
        QVERIFY2(bag, qPrintable(error));
        const QList<BagTopicInfo> topics = bag->topics(&error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        QHash<QString, BagTopicInfo> byName;
        for (const BagTopicInfo &t : topics)
            byName.insert(t.name, t);
        QCOMPARE(byName.size(), 4);
        const BagTopicInfo left = byName.value("/camera/left/image_raw");
        QCOMPARE(left.image, std::optional(RosImageType::Raw));
        QCOMPARE(left.encoding, QString("mono8"));
        QCOMPARE(left.width, 320);
        QCOMPARE(left.height, 240);
        QCOMPARE(left.messageCount, 6);
        QVERIFY(left.lastNs > left.firstNs);
        const BagTopicInfo right = byName.value("/camera/right/image_raw/compressed");
        QCOMPARE(right.image, std::optional(RosImageType::Compressed));
        QCOMPARE(right.encoding, QString("bgr8; png compressed bgr8"));
        QCOMPARE(right.width, 320);
        QVERIFY(!byName.value("/chatter").image);
        QCOMPARE(byName.value("/chatter").messageCount, 12);
    }

    // The window's quick listing (MCAP summary, then one message per image topic) says what a
    // full read says, except the per-topic time span.
    void quickListingAgreesWithAFullRead_data()
    {
        QTest::addColumn<QString>("name");
        const QJsonObject bags = groundTruth().value("bags").toObject();
        for (auto it = bags.begin(); it != bags.end(); ++it)
            QTest::newRow(qPrintable(it.key())) << it.key();
    }
    void quickListingAgreesWithAFullRead()
    {
        QFETCH(QString, name);
        const QString path =
            test::rosbagsDir() + u'/' +
            groundTruth().value("bags").toObject().value(name).toObject().value("path").toString();
        const BagListing full = RosBag::list(path);
        const BagListing quick = RosBag::list(path, true);
        QVERIFY2(full.error.isEmpty() && quick.error.isEmpty(),
                 qPrintable(full.error + quick.error));
        QCOMPARE(quick.topics.size(), full.topics.size());
        for (const BagTopicInfo &f : full.topics) {
            const auto q = std::find_if(quick.topics.cbegin(), quick.topics.cend(),
                                        [&](const BagTopicInfo &t) { return t.name == f.name; });
            QVERIFY(q != quick.topics.cend());
            QCOMPARE(q->type, f.type);
            QCOMPARE(q->messageCount, f.messageCount);
            QCOMPARE(q->encoding, f.encoding);
            QCOMPARE(q->width, f.width);
            QCOMPARE(q->height, f.height);
            QCOMPARE(q->problem, f.problem);
            QVERIFY(q->firstNs <= f.firstNs && q->lastNs >= f.lastNs);
        }
    }

    void checksTheDefinitionItDecodes_data()
    {
        QTest::addColumn<QString>("definition");
        QTest::addColumn<bool>("ros1");
        QTest::addColumn<bool>("matches");
        const QString image =
            "# comment\nstd_msgs/Header header # stamp\nuint32 height\nuint32 "
            "width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n";
        const QString ros2Header =
            "\n" + QString(80, '=') +
            "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
        const QString ros1Header =
            "\n" + QString(80, '=') +
            "\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
        QTest::newRow("none") << QString() << false << true;
        QTest::newRow("ros2") << image + ros2Header << false << true;
        QTest::newRow("ros1") << image + ros1Header << true << true;
        QTest::newRow("ros1 header in a ros2 bag") << image + ros1Header << false << false;
        QTest::newRow("extra field") << image + "uint32 sequence_number\n" << false << false;
        QTest::newRow("fields swapped")
            << QString(image).replace("uint32 height\nuint32 width", "uint32 width\nuint32 height")
            << false << false;
        QTest::newRow("constants ignored") << "uint8 FOO=1\n" + image << false << true;
    }
    void checksTheDefinitionItDecodes()
    {
        QFETCH(QString, definition);
        QFETCH(bool, ros1);
        QFETCH(bool, matches);
        const QString why = checkImageDefinition(
            definition, RosImageType::Raw, ros1 ? RosSerialization::Ros1 : RosSerialization::Cdr);
        QVERIFY2(why.isEmpty() == matches, qPrintable(why));
    }

    void decodesTheFormatsExample()
    {
        // The 2x2 mono8 Image of FORMATS.md section 4, byte for byte.
        const QByteArray bytes = QByteArray::fromHex("00010000"
                                                     "00f15365"
                                                     "05000000"
                                                     "04000000"
                                                     "63616d00"
                                                     "02000000"
                                                     "02000000"
                                                     "06000000"
                                                     "6d6f6e6f"
                                                     "38000000"
                                                     "02000000"
                                                     "04000000"
                                                     "0a141e28");
        QString error;
        const std::optional<RosImageMessage> image =
            decodeRosImage(bytes, RosImageType::Raw, RosSerialization::Cdr, &error);
        QVERIFY2(image, qPrintable(error));
        QCOMPARE(image->frameId, QString("cam"));
        QCOMPARE(image->encoding, QString("mono8"));
        QCOMPARE(image->width, 2u);
        QCOMPARE(image->step, 2u);
        QCOMPARE(image->data.toByteArray(), QByteArray::fromHex("0a141e28"));
        for (int cut = 0; cut < bytes.size(); ++cut) // every truncation is refused, none crashes
            QVERIFY(
                !decodeRosImage(bytes.left(cut), RosImageType::Raw, RosSerialization::Cdr, &error));
    }

    void convertsEveryRawEncoding_data()
    {
        QTest::addColumn<QString>("encoding");
        QTest::addColumn<int>("bytesPerPixel");
        QTest::addColumn<bool>("bigEndian");
        QTest::addColumn<int>("channels");
        QTest::addColumn<int>("depth");
        QTest::newRow("rgb8") << "rgb8" << 3 << false << 3 << CV_8U;
        QTest::newRow("bgra8") << "bgra8" << 4 << false << 3 << CV_8U;
        QTest::newRow("mono16 big-endian") << "mono16" << 2 << true << 1 << CV_16U;
        QTest::newRow("16UC1") << "16UC1" << 2 << false << 1 << CV_16U;
        QTest::newRow("bayer_grbg8") << "bayer_grbg8" << 1 << false << 3 << CV_8U;
        QTest::newRow("uyvy") << "uyvy" << 2 << false << 3 << CV_8U;
        QTest::newRow("yuyv") << "yuyv" << 2 << false << 3 << CV_8U;
        QTest::newRow("rgba16") << "rgba16" << 8 << false << 3 << CV_16U;
    }
    void convertsEveryRawEncoding()
    {
        QFETCH(QString, encoding);
        QFETCH(int, bytesPerPixel);
        QFETCH(bool, bigEndian);
        QFETCH(int, channels);
        QFETCH(int, depth);
        const int width = 6, height = 4, step = width * bytesPerPixel + 2; // padded rows
        QByteArray data(step * height, '\x40');
        data[step] = '\x01'; // second row, first byte
        RosImageMessage image;
        image.width = width;
        image.height = height;
        image.encoding = encoding;
        image.bigEndian = bigEndian;
        image.step = step;
        image.data = data;
        QString error;
        const cv::Mat pixels = rawImageToMat(image, &error, 100000000);
        QVERIFY2(!pixels.empty(), qPrintable(error));
        QCOMPARE(pixels.cols, width);
        QCOMPARE(pixels.rows, height);
        QCOMPARE(pixels.channels(), channels);
        QCOMPARE(pixels.depth(), depth);
        if (encoding == "mono16") // big-endian 0x01 0x40 is 0x0140
            QCOMPARE(int(pixels.at<quint16>(1, 0)), 0x0140);
        image.data = QByteArrayView(data).first(step * (height - 1)); // one row short
        QVERIFY(rawImageToMat(image, &error, 100000000).empty());
        QVERIFY2(error.contains("bytes"), qPrintable(error));
    }

    void refusesAnUnknownEncodingByName()
    {
        RosImageMessage image;
        image.width = image.height = 2;
        image.step = 4;
        image.encoding = "32FC1";
        const QByteArray data(8, '\0');
        image.data = data;
        QString error;
        QVERIFY(rawImageToMat(image, &error, 100000000).empty());
        QVERIFY2(error.contains("'32FC1'") && error.contains("mono8"), qPrintable(error));
    }
};

QTEST_GUILESS_MAIN(TestRosBag)
#include "tst_rosbag.moc"
