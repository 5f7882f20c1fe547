#include "evaluation/onnxdetector.h"
#include "testsupport.h"

#include <QFile>
#include <QLineF>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/core.hpp>

#include <array>
#include <cmath>
#include <limits>

using namespace markerlabel;

namespace {
QString model(const char *name)
{
    return QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/") + QString::fromLatin1(name);
}
} // namespace

class TestOnnxDetector : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_image;

private slots:
    void initTestCase()
    {
        // 128 x 64: letterboxed into 64 x 64 at scale 0.5 with 16 px of padding above and below.
        m_image = m_dir.filePath("wide.png");
        test::writeBytes(m_image,
                         test::encode(cv::Mat(64, 128, CV_8UC3, cv::Scalar::all(80)), ".png"));
    }

    void readsMetadata()
    {
        QString error;
        auto detector = OnnxDetector::load(model("tiny_yolo.onnx"), &error);
        QVERIFY2(detector, qPrintable(error));
        QCOMPARE(detector->names(), (QMap<int, QString>{{0, "C-CS1-O"}, {1, "102"}}));
        QCOMPARE(detector->inputSize(), QSize(64, 64));
    }

    void decodesLetterboxAndNms()
    {
        auto detector = OnnxDetector::load(model("tiny_yolo.onnx"), nullptr);
        QString error;
        const QList<ModelDetection> found = detector->detect(m_image, 0.25, 0.7, &error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        // Candidate 2 (class 0, overlapping) is suppressed, candidate 4 is under the floor,
        // candidate 3 survives because NMS is per class.
        QCOMPARE(found.size(), 2);
        QCOMPARE(found[0].classIndex, 0);
        QVERIFY(std::abs(found[0].confidence - 0.9) < 1e-6);
        // Input box (24, 24)-(40, 40) maps back to (48, 16)-(80, 48) in the 128 x 64 image.
        QVERIFY(QLineF(found[0].box.topLeft(), QPointF(48, 16)).length() < 0.01);
        QVERIFY(QLineF(found[0].box.bottomRight(), QPointF(80, 48)).length() < 0.01);
        QCOMPARE(found[1].classIndex, 1);
        QVERIFY(std::abs(found[1].confidence - 0.7) < 1e-6);
        // A higher floor keeps only the best.
        QCOMPARE(detector->detect(m_image, 0.75, 0.7, nullptr).size(), 1);
    }

    void endToEndLayout()
    {
        auto detector = OnnxDetector::load(model("tiny_yolo_e2e.onnx"), nullptr);
        QVERIFY(detector);
        QString error;
        const QList<ModelDetection> found = detector->detect(m_image, 0.25, 0.7, &error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        QCOMPARE(found.size(), 2);
        QCOMPARE(found[0].classIndex, 0);
        QVERIFY(QLineF(found[0].box.topLeft(), QPointF(48, 16)).length() < 0.01);
        QCOMPARE(found[1].classIndex, 1);
    }

    void badModelsAreClearErrors_data()
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("output shape")
            << model("tiny_bad_shape.onnx") << "unexpected output shape [1, 12]";
        QTest::newRow("class count")
            << model("tiny_yolo_wrong_nc.onnx") << "2 classes but the model's names list 3";
    }
    void badModelsAreClearErrors()
    {
        QFETCH(QString, file);
        QFETCH(QString, messagePart);
        auto detector = OnnxDetector::load(file, nullptr);
        QVERIFY(detector);
        QString error;
        QVERIFY(detector->detect(m_image, 0.25, 0.7, &error).isEmpty());
        QVERIFY2(error.contains(messagePart) && error.contains(file), qPrintable(error));
    }

    void unloadableFiles()
    {
        QString error;
        QVERIFY(!OnnxDetector::load(m_dir.filePath("none.onnx"), &error));
        QVERIFY(error.contains("none.onnx"));
        test::writeBytes(m_dir.filePath("junk.onnx"),
                         QByteArray("not a protobuf at all").repeated(10));
        QVERIFY(!OnnxDetector::load(m_dir.filePath("junk.onnx"), &error));
        QVERIFY(error.contains("junk.onnx"));
    }

    // A broken model's output (NaN, infinities, absurd class values) gives no detection from
    // those columns and never a non-finite box; found by fuzz_onnx_output.
    void brokenOutputValuesAreSkipped_data()
    {
        QTest::addColumn<bool>("endToEnd");
        QTest::newRow("[1, 4 + nc, N]") << false;
        QTest::newRow("[1, N, 6]") << true;
    }
    void brokenOutputValuesAreSkipped()
    {
        QFETCH(bool, endToEnd);
        const float nan = std::numeric_limits<float>::quiet_NaN(),
                    inf = std::numeric_limits<float>::infinity();
        // Four candidates: one good, then NaN box, NaN score, infinite box.
        const std::vector<std::array<float, 6>> rows{{100, 100, 40, 40, 0.9f, 1},
                                                     {nan, 100, 40, 40, 0.9f, 1},
                                                     {200, 200, 40, 40, nan, 1},
                                                     {300, 300, inf, 40, 0.9f, 1}};
        cv::Mat out;
        if (endToEnd) {
            const int shape[] = {1, 4, 6};
            out = cv::Mat(3, shape, CV_32F);
            for (int i = 0; i < 4; ++i)
                for (int k = 0; k < 6; ++k)
                    out.ptr<float>()[i * 6 + k] =
                        k < 4 ? (k < 2 ? rows[i][k] : rows[i][k - 2] + rows[i][k]) : rows[i][k];
            out.ptr<float>()[0 * 6 + 5] = 1; // the good one's class
        } else {
            const int shape[] = {1, 6, 4}; // 4 + 2 classes, 4 candidates
            out = cv::Mat(3, shape, CV_32F, cv::Scalar(0));
            for (int j = 0; j < 4; ++j) {
                for (int k = 0; k < 4; ++k)
                    out.ptr<float>()[k * 4 + j] = rows[j][k];
                out.ptr<float>()[(4 + 1) * 4 + j] = rows[j][4];
            }
        }
        QString error;
        const std::optional<QList<ModelDetection>> detections = OnnxDetector::decodeOutput(
            out, endToEnd ? 0 : 2, OnnxDetector::Letterbox{1.0, 0, 0}, 0.3, 0.45, &error);
        QVERIFY2(detections, qPrintable(error));
        QCOMPARE(detections->size(), 1);
        QCOMPARE(detections->first().classIndex, 1);
        QVERIFY(std::isfinite(detections->first().box.width()));
    }

    // Every Ultralytics layout, as a tensor: two candidates (one under the floor) of class 1 of 2,
    // a box at input (40, 20)–(80, 60) with a letterbox of scale 0.5 and 8 px on top, so the
    // image box is (80, 24)–(160, 104).
    void decodesEveryLayout_data()
    {
        QTest::addColumn<int>("task");
        QTest::addColumn<bool>("endToEnd");
        QTest::newRow("detect") << int(ModelTask::Detect) << false;
        QTest::newRow("detect end-to-end") << int(ModelTask::Detect) << true;
        QTest::newRow("pose") << int(ModelTask::Pose) << false;
        QTest::newRow("pose end-to-end") << int(ModelTask::Pose) << true;
        QTest::newRow("obb") << int(ModelTask::Obb) << false;
        QTest::newRow("obb end-to-end") << int(ModelTask::Obb) << true;
    }
    void decodesEveryLayout()
    {
        QFETCH(int, task);
        QFETCH(bool, endToEnd);
        OutputLayout layout;
        layout.task = ModelTask(task);
        layout.keypoints = layout.task == ModelTask::Pose ? 4 : 0;
        const int extra = layout.extraRows();
        const double angle = layout.task == ModelTask::Obb ? std::acos(-1.0) / 2 : 0; // 90°
        // Keypoints at the box's corners, clockwise from the top left, each seen (score 0.9).
        const std::vector<float> keypoints{40, 20, 0.9f, 80, 20, 0.9f, 80, 60, 0.9f, 40, 60, 0.9f};
        const std::vector<float> scores{0.85f, 0.2f};
        cv::Mat out;
        if (endToEnd) {
            const int width = layout.task == ModelTask::Obb ? 7 : 6 + extra;
            const int shape[] = {1, 2, width};
            out = cv::Mat(3, shape, CV_32F, cv::Scalar(0));
            for (int i = 0; i < 2; ++i) {
                float *row = out.ptr<float>() + i * width;
                const std::array<float, 4> box = layout.task == ModelTask::Obb
                                                     ? std::array<float, 4>{60, 40, 40, 40}
                                                     : std::array<float, 4>{40, 20, 80, 60};
                std::copy(box.begin(), box.end(), row);
                row[4] = scores[size_t(i)];
                row[5] = 1;
                if (layout.task == ModelTask::Obb)
                    row[6] = float(angle);
                for (int k = 0; k < extra && layout.task == ModelTask::Pose; ++k)
                    row[6 + k] = keypoints[size_t(k)];
            }
        } else {
            const int rows = 4 + 2 + extra;
            const int shape[] = {1, rows, 2};
            out = cv::Mat(3, shape, CV_32F, cv::Scalar(0));
            auto set = [&](int row, int j, float v) { out.ptr<float>()[row * 2 + j] = v; };
            for (int j = 0; j < 2; ++j) {
                set(0, j, 60), set(1, j, 40), set(2, j, 40), set(3, j, 40);
                set(4 + 1, j, scores[size_t(j)]);
                if (layout.task == ModelTask::Obb)
                    set(6, j, float(angle));
                for (int k = 0; k < extra && layout.task == ModelTask::Pose; ++k)
                    set(6 + k, j, keypoints[size_t(k)]);
            }
        }
        QString error;
        const std::optional<QList<ModelDetection>> detections = OnnxDetector::decodeOutput(
            out, 2, OnnxDetector::Letterbox{0.5, 0, 8}, 0.3, 0.45, &error, layout);
        QVERIFY2(detections, qPrintable(error));
        QCOMPARE(detections->size(), 1);
        const ModelDetection &d = detections->first();
        QCOMPARE(d.classIndex, 1);
        QCOMPARE(d.confidence, double(0.85f));
        auto near = [](QPointF a, QPointF b) { return QLineF(a, b).length() < 1e-3; };
        QVERIFY2(near(d.box.topLeft(), QPointF(80, 24)) &&
                     near(d.box.bottomRight(), QPointF(160, 104)),
                 qPrintable(QStringLiteral("%1,%2 %3x%4")
                                .arg(d.box.x())
                                .arg(d.box.y())
                                .arg(d.box.width())
                                .arg(d.box.height())));
        QCOMPARE(d.keypoints.size(), layout.task == ModelTask::Pose ? 4 : 0);
        if (layout.task == ModelTask::Pose) {
            QVERIFY(near(d.keypoints[0], QPointF(80, 24)));
            QVERIFY(near(d.keypoints[2], QPointF(160, 104)));
        }
        QCOMPARE(d.corners.has_value(), layout.task == ModelTask::Obb);
        if (d.corners) // a square turned by 90°: the same corners, starting one further on
            QVERIFY(near((*d.corners)[0], QPointF(160, 24)) &&
                    near((*d.corners)[2], QPointF(80, 104)));
    }

    // Overlapping candidates of one class are one detection, for every layout with NMS.
    void suppressesDuplicates_data()
    {
        QTest::addColumn<int>("task");
        QTest::newRow("detect") << int(ModelTask::Detect);
        QTest::newRow("pose") << int(ModelTask::Pose);
        QTest::newRow("obb") << int(ModelTask::Obb);
    }
    void suppressesDuplicates()
    {
        QFETCH(int, task);
        OutputLayout layout;
        layout.task = ModelTask(task);
        layout.keypoints = layout.task == ModelTask::Pose ? 4 : 0;
        const int rows = 4 + 1 + layout.extraRows();
        const int shape[] = {1, rows, 3};
        cv::Mat out(3, shape, CV_32F, cv::Scalar(0));
        auto set = [&](int row, int j, float v) { out.ptr<float>()[row * 3 + j] = v; };
        const float boxes[3][4] = {{60, 40, 40, 40}, {61, 41, 40, 40}, {200, 200, 30, 30}};
        for (int j = 0; j < 3; ++j) {
            for (int k = 0; k < 4; ++k)
                set(k, j, boxes[j][k]);
            set(4, j, 0.9f - 0.1f * j);
        }
        QString error;
        const auto detections = OnnxDetector::decodeOutput(out, 1, OnnxDetector::Letterbox{}, 0.3,
                                                           0.45, &error, layout);
        QVERIFY2(detections, qPrintable(error));
        QCOMPARE(detections->size(), 2);
        QCOMPARE(detections->first().confidence, double(0.9f));
    }

    void layoutFromMetadata_data()
    {
        QTest::addColumn<QString>("task");
        QTest::addColumn<QString>("kptShape");
        QTest::addColumn<int>("expected"); // -1: refused
        QTest::addColumn<int>("keypoints");
        QTest::newRow("none (older exports)")
            << QString() << QString() << int(ModelTask::Detect) << 0;
        QTest::newRow("detect") << "detect" << QString() << int(ModelTask::Detect) << 0;
        QTest::newRow("obb") << "obb" << QString() << int(ModelTask::Obb) << 0;
        QTest::newRow("pose") << "pose"
                              << "[4, 3]" << int(ModelTask::Pose) << 4;
        QTest::newRow("pose, x and y only") << "pose"
                                            << "[17, 2]" << int(ModelTask::Pose) << 17;
        QTest::newRow("pose without kpt_shape") << "pose" << QString() << -1 << 0;
        QTest::newRow("segment") << "segment" << QString() << -1 << 0;
    }
    void layoutFromMetadata()
    {
        QFETCH(QString, task);
        QFETCH(QString, kptShape);
        QFETCH(int, expected);
        QFETCH(int, keypoints);
        QMap<QString, QString> metadata;
        if (!task.isNull())
            metadata.insert("task", task);
        if (!kptShape.isNull())
            metadata.insert("kpt_shape", kptShape);
        QString error;
        const std::optional<OutputLayout> layout = OnnxDetector::layoutFrom(metadata, &error);
        QCOMPARE(layout.has_value(), expected >= 0);
        if (!layout) {
            QVERIFY2(error.contains(task == "pose" ? "kpt_shape" : task), qPrintable(error));
            return;
        }
        QCOMPARE(int(layout->task), expected);
        QCOMPARE(layout->keypoints, keypoints);
    }

    void namesFromPythonDicts()
    {
        QCOMPARE(OnnxDetector::parseNames("{0: 'a', 1: \"b c\", 10: 'M-SS-I'}"),
                 (QMap<int, QString>{{0, "a"}, {1, "b c"}, {10, "M-SS-I"}}));
        QVERIFY(OnnxDetector::parseNames("").isEmpty());
    }

    // An index that is no class index is said, not read as class 0 ("names list 1").
    void damagedNamesAreRefused_data()
    {
        QTest::addColumn<QString>("names");
        QTest::addColumn<QString>("said");
        QTest::newRow("overflowing") << "{99999999999: '102'}"
                                     << "99999999999 is no class index";
        QTest::newRow("negative") << "{0: '101', -1: '102'}"
                                  << "-1 is no class index";
        QTest::newRow("twice") << "{0: '101', 0: '102'}"
                               << "class 0 is named twice";
    }
    void damagedNamesAreRefused()
    {
        QFETCH(QString, names);
        QFETCH(QString, said);
        QString error;
        QVERIFY(OnnxDetector::parseNames(names, &error).isEmpty());
        QVERIFY2(error.contains(said), qPrintable(error));
    }

    // A model that emits a box everywhere is decoded in linear time: the best candidates are
    // kept for NMS and at most kMaxDetections after it, and the cut is named.
    void aFloodOfBoxesIsCappedAndNamed_data()
    {
        QTest::addColumn<int>("boxes");
        QTest::addColumn<bool>("endToEnd");
        QTest::newRow("8,400 (one Ultralytics 640 output)") << 8400 << false;
        QTest::newRow("100,000") << 100000 << false;
        QTest::newRow("end to end, 10,000 rows") << 10000 << true;
    }
    void aFloodOfBoxesIsCappedAndNamed()
    {
        QFETCH(int, boxes);
        QFETCH(bool, endToEnd);
        // Non-overlapping 2x2 boxes on a grid, scores rising with the index (so the best are the
        // last ones: the cut must keep those).
        const int shape[] = {1, endToEnd ? boxes : 5, endToEnd ? 6 : boxes};
        cv::Mat out(3, shape, CV_32F, cv::Scalar(0));
        float *v = out.ptr<float>();
        for (int j = 0; j < boxes; ++j) {
            const float x = float(j % 300) * 4, y = float(j / 300) * 4;
            const float score = 0.5f + 0.49f * float(j) / float(boxes);
            if (endToEnd) {
                float *row = v + qsizetype(j) * 6;
                row[0] = x, row[1] = y, row[2] = x + 2, row[3] = y + 2, row[4] = score, row[5] = 0;
            } else {
                const float values[5] = {x + 1, y + 1, 2, 2, score};
                for (int k = 0; k < 5; ++k)
                    v[qsizetype(k) * boxes + j] = values[k];
            }
        }
        QString error, note;
        const auto detections = OnnxDetector::decodeOutput(out, 1, OnnxDetector::Letterbox{}, 0.3,
                                                           0.45, &error, {}, &note);
        QVERIFY2(detections, qPrintable(error));
        QCOMPARE(detections->size(), OnnxDetector::kMaxDetections);
        QVERIFY2(note.contains(QString::number(OnnxDetector::kMaxDetections)), qPrintable(note));
        if (!endToEnd) // the best were kept, best first
            QCOMPARE(float(detections->first().confidence),
                     0.5f + 0.49f * float(boxes - 1) / float(boxes));
    }
};

QTEST_GUILESS_MAIN(TestOnnxDetector)
#include "tst_onnxdetector.moc"
