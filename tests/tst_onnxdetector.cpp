#include "evaluation/onnxdetector.h"
#include "testsupport.h"

#include <QFile>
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

    void namesFromPythonDicts()
    {
        QCOMPARE(OnnxDetector::parseNames("{0: 'a', 1: \"b c\", 10: 'M-SS-I'}"),
                 (QMap<int, QString>{{0, "a"}, {1, "b c"}, {10, "M-SS-I"}}));
        QVERIFY(OnnxDetector::parseNames("").isEmpty());
    }
};

QTEST_GUILESS_MAIN(TestOnnxDetector)
#include "tst_onnxdetector.moc"
