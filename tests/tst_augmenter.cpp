#include "detection/framedetector.h"
#include "export/augmenter.h"
#include "testsupport.h"

#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgproc.hpp>

using namespace markerlabel;

namespace {
// Two markers on a textured 640x480 frame; returns their corners.
QList<AugmentLabel> writeFrame(const QString &path, int idA, int idB)
{
    cv::Mat image = test::imageWithMarker(idA, 90, 80, 100);
    cv::Mat second = test::imageWithMarker(idB, 70, 0, 0, 110, 110);
    second(cv::Rect(0, 0, 90, 90)).copyTo(image(cv::Rect(420, 300, 90, 90)));
    cv::Mat colour;
    cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
    test::writeBytes(path, test::encode(colour, ".png"));
    return {{0, {QPointF(80, 100), QPointF(170, 100), QPointF(170, 190), QPointF(80, 190)}},
            {1, {QPointF(420, 300), QPointF(490, 300), QPointF(490, 370), QPointF(420, 370)}}};
}

// Every label of an augmented image must coincide with a marker ArUco finds there.
int labelsConfirmedByDetection(const AugmentedImage &image, const QString &path)
{
    test::writeBytes(path, image.jpeg);
    DetectorConfig config;
    config.markers = MarkerSet::fromIds("DICT_ARUCO_ORIGINAL", allMarkerIds("DICT_ARUCO_ORIGINAL"));
    const FrameDetection d = FrameDetector::create(config, nullptr)->detectFile(1, path);
    int confirmed = 0;
    for (const AugmentLabel &l : image.labels) {
        for (const Label &found : d.labels) {
            double error = 0;
            for (int i = 0; i < 4; ++i)
                error = std::max(error, QLineF(found.corners[i], l.corners[i]).length());
            if (error < 4.0)
                ++confirmed;
        }
    }
    return confirmed;
}
} // namespace

class TestAugmenter : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;

private slots:
    void labelsFollowTheMarkers_data()
    {
        QTest::addColumn<bool>("relocate");
        QTest::addColumn<quint64>("key");
        for (quint64 key = 1; key <= 6; ++key) {
            QTest::newRow(qPrintable(QStringLiteral("scale %1").arg(key))) << false << key;
            QTest::newRow(qPrintable(QStringLiteral("location %1").arg(key))) << true << key;
        }
    }
    void labelsFollowTheMarkers()
    {
        QFETCH(bool, relocate);
        QFETCH(quint64, key);
        const QList<AugmentLabel> labels = writeFrame(m_dir.filePath("a.png"), 101, 102);
        writeFrame(m_dir.filePath("b.png"), 111, 112);
        AugmentOptions options;
        options.brightness = 0.3; // keep the markers readable for the check
        options.randomLocation = relocate;
        const Augmenter augmenter(options);
        QString error;
        const std::optional<AugmentedImage> out = augmenter.augment(
            m_dir.filePath("a.png"), labels, relocate ? m_dir.filePath("b.png") : QString(),
            relocate ? QList<AugmentLabel>{} : QList<AugmentLabel>{}, key, &error);
        QVERIFY2(out, qPrintable(error));
        QCOMPARE(out->size, QSize(640, 480));
        QCOMPARE(out->labels.size(), labels.size());
        QCOMPARE(labelsConfirmedByDetection(*out, m_dir.filePath("out.jpg")), int(labels.size()));
        for (const AugmentLabel &l :
             out->labels) // no flips: corner order keeps the marker's orientation
            QVERIFY(l.corners[1].x() > l.corners[0].x());
    }

    void sameKeySameImage()
    {
        const QList<AugmentLabel> labels = writeFrame(m_dir.filePath("c.png"), 121, 122);
        const Augmenter augmenter;
        const auto a = augmenter.augment(m_dir.filePath("c.png"), labels, {}, {}, 42, nullptr);
        const auto b = augmenter.augment(m_dir.filePath("c.png"), labels, {}, {}, 42, nullptr);
        const auto c = augmenter.augment(m_dir.filePath("c.png"), labels, {}, {}, 43, nullptr);
        QCOMPARE(a->jpeg, b->jpeg);
        QVERIFY(a->jpeg != c->jpeg);
    }

    void blurSynthesisKeepsLabelsAndBlurs()
    {
        const QList<AugmentLabel> labels = writeFrame(m_dir.filePath("d.png"), 131, 132);
        AugmentOptions options;
        options.maxMotionBlur = 30;
        options.maxDefocus = 8;
        const Augmenter augmenter(options);
        for (quint64 key = 1; key <= 4; ++key) {
            const auto out = augmenter.blurSynthesis(m_dir.filePath("d.png"), labels, key, nullptr);
            QVERIFY(out);
            QCOMPARE(out->labels.size(), labels.size());
            QCOMPARE(out->labels[0].corners[0], labels[0].corners[0]);
            QVERIFY(out->description.contains("blur") || out->description.contains("defocus"));
            test::writeBytes(m_dir.filePath("blurred.jpg"), out->jpeg);
            DetectorConfig config;
            config.markers = *MarkerSet::preset("rcll");
            auto detector = FrameDetector::create(config, nullptr);
            QVERIFY(detector->detectFile(1, m_dir.filePath("blurred.jpg")).sharpness <
                    detector->detectFile(1, m_dir.filePath("d.png")).sharpness);
        }
    }

    void missingImageIsAnError()
    {
        QString error;
        QVERIFY(!Augmenter().augment(m_dir.filePath("none.png"), {}, {}, {}, 1, &error));
        QVERIFY(error.contains("none.png"));
    }
};

QTEST_GUILESS_MAIN(TestAugmenter)
#include "tst_augmenter.moc"
