// The detector as a whole: the demo set read without a wrong ID, the robust passes' gain, real
// photos' corners, the marker set deciding label or ignored, a half-size read labelled at the
// frame's resolution, small markers, failures and the configuration.
#include "detectorfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestFrameDetector : public QObject, protected DetectorFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(true); }

    void demoHasNoWrongIdsAndFindsSharpMarkers()
    {
        auto detector = detectorFor(*MarkerSet::preset("rcll"));
        QHash<QString, int> truth, found;
        int wrong = 0, ignoredForeign = 0, foreign = 0;
        for (const DemoFrame &frame : m_demo) {
            const FrameDetection d =
                detector->detectFile(1, QDir(m_dir.filePath("demo")).filePath(frame.file));
            QVERIFY2(d.ok, qPrintable(d.error));
            QCOMPARE(QSize(d.width, d.height), QSize(1280, 720));
            for (const DemoMarker &m : frame.markers) {
                if (!m.whitelisted) {
                    ++foreign;
                    continue;
                }
                ++truth[frame.condition];
                for (const Label &l : d.labels)
                    if (l.markerId == m.id && iou(l.box, boundingBox(m.corners)) >= 0.5)
                        ++found[frame.condition];
            }
            for (const Label &l : d.labels) {
                bool matched = false;
                for (const DemoMarker &m : frame.markers)
                    matched |= m.id == l.markerId && iou(l.box, boundingBox(m.corners)) >= 0.5;
                if (!matched)
                    ++wrong;
                QCOMPARE(l.source, LabelSource::Aruco);
                QCOMPARE(l.status, LabelStatus::Auto);
                QCOMPARE(l.pass, QStringLiteral("default"));
            }
            for (const IgnoredMarker &m : d.ignored) {
                QVERIFY(!MarkerSet::preset("rcll")->allows(m.markerId));
                ++ignoredForeign;
            }
            if (frame.condition == QLatin1String("negative")) {
                QVERIFY(d.labels.isEmpty());
                // Flagged only with a reason beyond being empty; then no_marker_found says so too.
                QCOMPARE(d.flags.contains("needs_review"), d.flags.contains("no_marker_found"));
            }
        }
        QCOMPARE(wrong, 0);
        QVERIFY(foreign > 0);
        QVERIFY(ignoredForeign > 0);
        const double sharpRecall = double(found["sharp"]) / truth["sharp"];
        const double motionRecall = double(found["motion"]) / truth["motion"];
        qInfo("plain OpenCV recall on demo: sharp %.2f, motion %.2f, defocus %.2f", sharpRecall,
              motionRecall, double(found["defocus"]) / truth["defocus"]);
        QVERIFY(sharpRecall >= 0.9);
        QVERIFY(motionRecall < sharpRecall); // the demo has frames plain OpenCV cannot read
    }

    // The robust passes find what plain OpenCV finds and, on the blurred frames, at least 15
    // points more of the markers (the target), never a wrong ID. An automatic label from the
    // extra passes was read on two different images; what one image alone gave is a suggestion.
    void robustPassesAddRecallWithoutWrongIds()
    {
        auto plain = detectorFor(*MarkerSet::preset("rcll"), "default");
        auto robust = detectorFor(*MarkerSet::preset("rcll"), "robust");
        int blurred = 0, plainFound = 0, robustFound = 0, sharp = 0, plainSharp = 0,
            robustSharp = 0;
        int wrong = 0, deblurred = 0, suggested = 0;
        // The images behind each pass: a label needs passes from two of them.
        // (soft_*: the cells' means compared with the whitelisted codes on that image.)
        const QHash<QString, int> imageOf{{"soft_full", 0},
                                          {"half", 1},
                                          {"soft_half", 1},
                                          {"deblurred_half", 2},
                                          {"soft_deblurred_half", 2},
                                          {"deblurred_quarter", 3},
                                          {"soft_deblurred_quarter", 3},
                                          {"soft_deblurred_full", 4},
                                          {"refocused_half", 5},
                                          {"soft_refocused_half", 5},
                                          {"soft_refocused_full", 6}};
        for (const DemoFrame &frame : m_demo) {
            const QString file = QDir(m_dir.filePath("demo")).filePath(frame.file);
            const FrameDetection p = plain->detectFile(1, file), r = robust->detectFile(1, file);
            auto found = [&](const FrameDetection &d) {
                int n = 0;
                for (const DemoMarker &m : frame.markers)
                    for (const Label &l : d.labels)
                        n += l.status == LabelStatus::Auto && l.markerId == m.id &&
                             iou(l.box, boundingBox(m.corners)) >= 0.5;
                return n;
            };
            const bool isBlurred = frame.condition == QLatin1String("motion") ||
                                   frame.condition == QLatin1String("defocus");
            int whitelisted = 0;
            for (const DemoMarker &m : frame.markers)
                whitelisted += m.whitelisted;
            (isBlurred ? blurred : sharp) += whitelisted;
            (isBlurred ? plainFound : plainSharp) += found(p);
            (isBlurred ? robustFound : robustSharp) += found(r);
            for (const Label &l : r.labels) {
                bool matched = false;
                for (const DemoMarker &m : frame.markers)
                    matched |= m.id == l.markerId && iou(l.box, boundingBox(m.corners)) >= 0.5;
                wrong += !matched;
                suggested += l.status == LabelStatus::Suggested;
                deblurred += l.status == LabelStatus::Auto && l.pass.contains("deblurred");
                if (l.pass == QLatin1String("default") ||
                    l.pass == QLatin1String("default+checked_small")) {
                    QCOMPARE(l.status, LabelStatus::Auto);
                    continue;
                }
                QSet<int> images;
                for (const QString &pass : l.pass.split(u'+')) {
                    QVERIFY2(imageOf.contains(pass), qPrintable(l.pass));
                    images.insert(imageOf.value(pass));
                }
                QCOMPARE(l.status, images.size() >= 2 ? LabelStatus::Auto : LabelStatus::Suggested);
            }
        }
        const double plainRecall = double(plainFound) / blurred,
                     robustRecall = double(robustFound) / blurred;
        qInfo("blurred frames: plain %d, robust %d of %d (recall %.2f -> %.2f; %d deblurred); "
              "sharp: %d, %d of %d; %d suggestions",
              plainFound, robustFound, blurred, plainRecall, robustRecall, deblurred, plainSharp,
              robustSharp, sharp, suggested);
        QVERIFY(robustRecall >= plainRecall + 0.15);
        QVERIFY(robustSharp >= plainSharp);
        QVERIFY(deblurred > 0);
        QCOMPARE(wrong, 0);
    }

    void realPhotoCornersMatchGroundTruth()
    {
        QFile file(QDir(test::realDataDir()).filePath("ground_truth.json"));
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonObject truth = QJsonDocument::fromJson(file.readAll())
                                      .object()
                                      .value("singlemarkersoriginal.jpg")
                                      .toObject();
        auto detector =
            detectorFor(MarkerSet::fromIds("DICT_6X6_250", allMarkerIds("DICT_6X6_250")));
        const FrameDetection d = detector->detectFile(
            1, QDir(test::realDataDir()).filePath("singlemarkersoriginal.jpg"));
        QVERIFY(d.ok);
        const QJsonArray markers = truth.value("markers").toArray();
        QCOMPARE(d.labels.size(), markers.size());
        for (const QJsonValue &v : markers) {
            const int id = v.toObject().value("id").toInt();
            const auto it = std::find_if(d.labels.cbegin(), d.labels.cend(),
                                         [&](const Label &l) { return l.markerId == id; });
            QVERIFY2(it != d.labels.cend(), qPrintable(QString::number(id)));
            const QJsonArray corners = v.toObject().value("corners").toArray();
            for (int i = 0; i < 4; ++i) {
                const QPointF expected(corners[i].toArray()[0].toDouble(),
                                       corners[i].toArray()[1].toDouble());
                QVERIFY((it->corners[i] - expected).manhattanLength() < 4);
            }
        }
    }

    void whitelistDecidesLabelOrIgnored_data()
    {
        QTest::addColumn<QString>("ids");
        QTest::addColumn<int>("labels");
        QTest::addColumn<int>("ignored");
        QTest::newRow("whitelisted") << "100" << 1 << 0;
        QTest::newRow("whole dictionary") << "0-1023" << 1 << 0;
        QTest::newRow("not whitelisted") << "1,2,3" << 0 << 1;
    }
    void whitelistDecidesLabelOrIgnored()
    {
        QFETCH(QString, ids);
        QFETCH(int, labels);
        QFETCH(int, ignored);
        auto detector =
            detectorFor(MarkerSet::fromIds("DICT_ARUCO_ORIGINAL", *MarkerSet::parseIdList(ids)));
        const FrameDetection d =
            detector->detectFile(7, QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg"));
        QVERIFY(d.ok);
        QCOMPARE(d.labels.size(), labels);
        QCOMPARE(d.ignored.size(), ignored);
        if (labels) {
            QCOMPARE(d.labels[0].markerId, 100);
            QCOMPARE(d.labels[0].frameId, 7);
            QVERIFY(d.labels[0].box.width() > 80);
        } else {
            QCOMPARE(d.ignored[0].markerId, 100);
            QVERIFY(d.flags.contains("ignored_marker"));
        }
    }

    // The plain pass reads the frame with OpenCV's 13 px thresholding window and the half image
    // with the same window; a marker only the half image gives is read again on the frame around
    // it with the 23 px window, so its label has the frame's corners, not the half image's
    // doubled (2-3 px off on these). Camera-set stills whose marker the 13 px window misses.
    void aMarkerReadAtHalfSizeIsLabelledAtTheFramesResolution_data()
    {
        QTest::addColumn<int>("seed");
        QTest::addColumn<int>("still");
        QTest::addColumn<int>("id");
        QTest::newRow("seed 1, 204, 169 px") << 1 << 27 << 204;
        QTest::newRow("seed 1, 131, 95 px") << 1 << 70 << 131;
    }
    void aMarkerReadAtHalfSizeIsLabelledAtTheFramesResolution()
    {
        QFETCH(int, seed);
        QFETCH(int, still);
        QFETCH(int, id);
        DemoFrame frame;
        QString file;
        QVERIFY(renderCameraStill(seed, still, frame, file));
        const cv::Mat gray = cv::imread(file.toStdString(), cv::IMREAD_GRAYSCALE);
        QVERIFY(!gray.empty());
        const int dictionary = *aruco::dictionaryId(QStringLiteral("DICT_ARUCO_ORIGINAL"));
        const auto openCvRead = [&](int window,
                                    const cv::Mat &image) -> std::optional<aruco::Quad> {
            aruco::DetectorTuning tuning;
            tuning.adaptiveThreshWinSizeMin = tuning.adaptiveThreshWinSizeMax = window;
            std::vector<aruco::Quad> corners, rejected;
            std::vector<int> ids;
            aruco::Detector(dictionary, tuning).detect(image, corners, ids, rejected);
            for (size_t i = 0; i < ids.size(); ++i)
                if (ids[i] == id)
                    return corners[i];
            return std::nullopt;
        };
        // What makes the row: the frame's 13 px window misses the marker, the half image's reads
        // it.
        cv::Mat half;
        cv::resize(gray, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        QVERIFY(!openCvRead(13, gray));
        QVERIFY(openCvRead(13, half));
        const std::optional<aruco::Quad> wide = openCvRead(23, gray);
        QVERIFY(wide);
        const DemoMarker *marker = markerOf(frame, id);
        QVERIFY(marker);
        for (const char *passes : {"default", "robust"}) {
            const FrameDetection d =
                detectorFor(*MarkerSet::preset("rcll"), passes)->detectFile(1, file);
            const auto label =
                std::find_if(d.labels.cbegin(), d.labels.cend(), [&](const Label &l) {
                    return l.markerId == id && iou(l.box, boundingBox(marker->corners)) >= 0.5;
                });
            QVERIFY2(label != d.labels.cend(), passes);
            QCOMPARE(label->status, LabelStatus::Auto);
            QCOMPARE(label->pass, QStringLiteral("default"));
            for (int c = 0; c < 4; ++c)
                QVERIFY2(
                    QLineF(label->corners[c], QPointF((*wide)[size_t(c)].x, (*wide)[size_t(c)].y))
                            .length() < 0.5,
                    qPrintable(QStringLiteral("%1: corner %2").arg(QLatin1String(passes)).arg(c)));
        }
    }

    // chocclusion_original.jpg: 13 DICT_6X6_250 markers, six of them 18-20 px on their shortest
    // side. Below the smallest side a read is kept when its own code fits the cells clearly, so
    // all 13 are labelled, with their ground-truth corners and no other label.
    void smallMarkersOnARealPhotoAreKept()
    {
        QFile file(QDir(test::realDataDir()).filePath("ground_truth.json"));
        QVERIFY(file.open(QIODevice::ReadOnly));
        const QJsonArray markers = QJsonDocument::fromJson(file.readAll())
                                       .object()
                                       .value("chocclusion_original.jpg")
                                       .toObject()
                                       .value("markers")
                                       .toArray();
        QCOMPARE(markers.size(), 13);
        for (const QString &passes : {QStringLiteral("default"), QStringLiteral("robust")}) {
            const FrameDetection d =
                detectorFor(MarkerSet::fromIds("DICT_6X6_250", allMarkerIds("DICT_6X6_250")),
                            passes)
                    ->detectFile(1, QDir(test::realDataDir()).filePath("chocclusion_original.jpg"));
            QCOMPARE(d.labels.size(), markers.size());
            int small = 0;
            for (const QJsonValue &v : markers) {
                const int id = v.toObject().value("id").toInt();
                const auto it = std::find_if(d.labels.cbegin(), d.labels.cend(),
                                             [&](const Label &l) { return l.markerId == id; });
                QVERIFY2(it != d.labels.cend(), qPrintable(QString::number(id)));
                QCOMPARE(it->status, LabelStatus::Auto);
                small += it->pass.contains("checked_small");
            }
            QVERIFY(small >= 5);
            QVERIFY(!d.flags.contains(QLatin1String(flag::SmallMarker)));
        }
    }

    // Below the smallest side (20 px) a read is kept when the code fits the cells clearly: a
    // clean 14 px marker is labelled; under 10 px (7 cells of under 1.5 px) nothing is.
    void smallReadsNeedTheirCodeToFit_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<int>("labels");
        QTest::newRow("14 px") << 14 << 1;
        QTest::newRow("21 px, above the smallest side") << 21 << 1;
    }
    void smallReadsNeedTheirCodeToFit()
    {
        QFETCH(int, side);
        QFETCH(int, labels);
        const cv::Mat pattern =
            aruco::renderMarker(*aruco::dictionaryId("DICT_ARUCO_ORIGINAL"), 101, 7);
        cv::Mat image(120, 160, CV_8U, cv::Scalar(220)), big;
        cv::resize(pattern, big, cv::Size(side, side), 0, 0, cv::INTER_NEAREST);
        big.copyTo(image(cv::Rect(70, 50, side, side)));
        const QString file = m_dir.filePath("small.png");
        QVERIFY(cv::imwrite(file.toStdString(), image));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "default")->detectFile(1, file);
        QCOMPARE(int(d.labels.size()), labels);
        QCOMPARE(d.labels.first().markerId, 101);
        QCOMPARE(d.labels.first().pass.contains("checked_small"), side < 20);
    }

    void smallMarkersAndBorders_data()
    {
        QTest::addColumn<int>("side");
        QTest::addColumn<int>("x");
        QTest::addColumn<int>("labels");
        QTest::addColumn<bool>("atBorder");
        QTest::newRow("large") << 120 << 200 << 1 << false;
        QTest::newRow("below the smallest side, its code clear") << 14 << 200 << 1 << false;
        // 18 px: cells of 2.6 px blend with their neighbours, so the code does not fit clearly.
        QTest::newRow("below the smallest side, its code unclear") << 18 << 200 << 0 << false;
        QTest::newRow("touching the edge") << 120 << 1 << 1 << true;
    }
    void smallMarkersAndBorders()
    {
        QFETCH(int, side);
        QFETCH(int, x);
        QFETCH(int, labels);
        QFETCH(bool, atBorder);
        const QString file = m_dir.filePath(QStringLiteral("synthetic-%1-%2.png").arg(side).arg(x));
        test::writeBytes(file, test::encode(test::imageWithMarker(101, side, x, 150), ".png"));
        auto detector = detectorFor(*MarkerSet::preset("rcll"));
        const FrameDetection d = detector->detectFile(1, file);
        QVERIFY(d.ok);
        QCOMPARE(d.labels.size(), labels);
        QCOMPARE(d.flags.contains("marker_at_border"), atBorder);
        QCOMPARE(d.flags.contains("needs_review"), labels == 0 || atBorder);
        QCOMPARE(d.flags.contains("small_marker"), labels == 0); // read, but too small to label
        QCOMPARE(d.hints.size(), labels == 0 ? 1 : 0);           // and where it is
        if (labels == 0) {
            QCOMPARE(d.hints.first().reason, QStringLiteral("small_marker"));
            QVERIFY(boundingBox(d.hints.first().corners).intersects(QRectF(x, 150, side, side)));
        }
        QVERIFY(d.sharpness > 0);
        QCOMPARE(d.signature.size(), 32 * 18);
    }

    void unknownDictionaryIsAnError()
    {
        DetectorConfig config;
        config.markers = MarkerSet::fromIds("DICT_9X9_7", {1});
        QString error;
        QVERIFY(!FrameDetector::create(config, &error));
        QVERIFY(error.contains("DICT_9X9_7") && error.contains("DICT_ARUCO_ORIGINAL"));
        QVERIFY(isKnownDictionary("dict_6x6_250"));
        QCOMPARE(allMarkerIds("DICT_4X4_50").size(), 50);
    }

    void unreadableFileIsAFailedFrame()
    {
        test::writeBytes(m_dir.filePath("broken.jpg"), "garbage");
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"))->detectFile(3, m_dir.filePath("broken.jpg"));
        QVERIFY(!d.ok);
        QCOMPARE(d.frameId, 3);
        QVERIFY(!d.error.isEmpty());
    }

    // Images too small for a marker are detected (nothing found), never an error, with both
    // pass sets: a throw there once ended the rest of an annotate run.
    void tinyImagesAreFramesWithoutMarkers_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::addColumn<QString>("passes");
        for (const char *passes : {"default", "robust"})
            for (const QSize size :
                 {QSize(1, 1), QSize(2, 2), QSize(1, 300), QSize(300, 3), QSize(39, 39)})
                QTest::addRow("%s %dx%d", passes, size.width(), size.height())
                    << size << QString::fromLatin1(passes);
    }
    void tinyImagesAreFramesWithoutMarkers()
    {
        QFETCH(QSize, size);
        QFETCH(QString, passes);
        const QString file =
            m_dir.filePath(QStringLiteral("tiny-%1x%2.png").arg(size.width()).arg(size.height()));
        test::writeBytes(file, test::encode(cv::Mat(size.height(), size.width(), CV_8UC3,
                                                    cv::Scalar(30, 200, 90)),
                                            ".png"));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), passes)->detectFile(5, file);
        QVERIFY2(d.ok, qPrintable(d.error));
        QCOMPARE(d.width, size.width());
        QVERIFY(d.labels.isEmpty());
    }

    void configRoundTrip()
    {
        DetectorConfig config;
        config.markers = *MarkerSet::preset("rcll");
        config.params.plain.minMarkerSide = 33;
        const std::optional<DetectorConfig> back = DetectorConfig::fromJson(config.toJson());
        QVERIFY(back);
        QCOMPARE(back->params.plain.minMarkerSide, 33);
        QCOMPARE(back->markers, config.markers);
        QCOMPARE(config.toJson().value("opencv").toString(), openCvVersion());
    }
};

QTEST_GUILESS_MAIN(TestFrameDetector)
#include "tst_framedetector.moc"
