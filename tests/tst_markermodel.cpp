// The committed assist model (tests/data/assist/marker_detector.onnx, trained by
// train_marker_model.py on MarkerLabel's own export of automatic labels, camera-like seeds
// 11-22): it loads through OpenCV DNN as an Ultralytics detect export, its names are the RCLL
// classes, and on camera-like frames it was not trained on (seed 104) it finds markers where
// they are. Through assist, a verified suggestion never carries a wrong ID.
#include "demo/demogenerator.h"
#include "evaluation/onnxdetector.h"
#include "jobs/annotatejob.h"
#include "jobs/assistjob.h"
#include "media/importer.h"
#include "testsupport.h"

#include <QDir>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
const QString kModel = QStringLiteral(MARKERLABEL_TEST_DATA "/assist/marker_detector.onnx");
const QString kBackgrounds = QStringLiteral("/usr/share/doc/opencv-doc/examples/data");

struct Truth {
    int id;
    QRectF box;
};
} // namespace

class TestMarkerModel : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_frames;

private slots:
    void initTestCase()
    {
        QStringList backgrounds = DemoGenerator::backgroundPhotos(kBackgrounds);
        if (backgrounds.isEmpty()) // opencv-doc missing: the real photos of the tests instead
            backgrounds = DemoGenerator::backgroundPhotos(test::realDataDir());
        QVERIFY(!backgrounds.isEmpty());
        CameraSetOptions options;
        options.seed = 104;
        options.frames = 16;
        options.sequences = 0;
        options.backgrounds = backgrounds;
        QString error;
        m_frames = DemoGenerator::generateCameraSet(m_dir.filePath("cam"), options, &error);
        QVERIFY2(!m_frames.isEmpty(), qPrintable(error));
    }

    void loadsAsAnUltralyticsDetectExport()
    {
        QString error;
        const std::unique_ptr<OnnxDetector> net = OnnxDetector::load(kModel, &error);
        QVERIFY2(net, qPrintable(error));
        QCOMPARE(net->layout().task, ModelTask::Detect);
        QCOMPARE(net->inputSize(), QSize(576, 336));
        const MarkerSet rcll = *MarkerSet::preset(QStringLiteral("rcll"));
        QCOMPARE(net->names().size(), rcll.classes().size());
        QCOMPARE(rcll.markerIdsOfClassNames(net->names(), &error).size(), rcll.classes().size());
    }

    // Boxes land on markers: most detections at 0.3 overlap a marker of the ground truth.
    void findsMarkersOnFramesItWasNotTrainedOn()
    {
        QString error;
        const std::unique_ptr<OnnxDetector> net = OnnxDetector::load(kModel, &error);
        QVERIFY(net);
        const MarkerSet rcll = *MarkerSet::preset(QStringLiteral("rcll"));
        const QHash<int, int> ids = rcll.markerIdsOfClassNames(net->names(), &error);
        int detections = 0, onMarker = 0, rightId = 0, markers = 0;
        for (const DemoFrame &f : std::as_const(m_frames)) {
            QList<Truth> truth;
            for (const DemoMarker &m : f.markers)
                if (m.whitelisted)
                    truth << Truth{m.id, boundingBox(m.corners)};
            markers += int(truth.size());
            const QList<ModelDetection> found =
                net->detect(m_dir.filePath("cam/" + f.file), 0.3, 0.7, &error);
            QVERIFY2(error.isEmpty(), qPrintable(error));
            for (const ModelDetection &d : found) {
                ++detections;
                for (const Truth &t : truth)
                    if (iou(t.box, d.box) >= 0.5) {
                        ++onMarker;
                        rightId += ids.value(d.classIndex) == t.id ? 1 : 0;
                        break;
                    }
            }
        }
        qInfo("%d markers; %d detections at 0.3, %d on a marker, %d with its ID", markers,
              detections, onMarker, rightId);
        // Measured with the committed file: 29 markers, 29 detections, 24 on a marker, 14 with
        // its ID. The bars leave room, and the untrained-ID model before it (0 right IDs) fails.
        QVERIFY(detections >= markers / 3);
        QVERIFY(onMarker * 3 >= detections * 2);
        QVERIFY(rightId * 4 >= detections);
    }

    void verifiedSuggestionsCarryTheRightId()
    {
        ProjectStore store;
        QVERIFY(store.open(m_dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        QVERIFY(store.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll"))));
        test::addImported(store, {m_dir.filePath("cam")});
        DetectorConfig config;
        config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        // Plain OpenCV leaves blurred markers unread: the model's boxes lead the robust passes
        // (the check of every proposal) to them.
        config.passes = QStringLiteral("default");
        QVERIFY(store.setDetectorConfig(config));
        AnnotateJob annotate(&store, FrameDetector::create(config, nullptr),
                             store.framesToAnnotate(false), 2);
        QVERIFY(test::runToEnd(annotate));
        AssistRequest request;
        request.model = kModel;
        request.frames = AssistFrames::All;
        request.confidence = 0.3;
        AssistJob assist(&store, request);
        QVERIFY(test::runToEnd(assist));
        QVERIFY2(!assist.hasFailed(), qPrintable(assist.errorString()));
        QHash<QString, QList<Truth>> truth;
        for (const DemoFrame &f : std::as_const(m_frames))
            for (const DemoMarker &m : f.markers)
                truth[QDir::cleanPath(m_dir.filePath("cam/" + f.file))]
                    << Truth{m.id, boundingBox(m.corners)};
        int verified = 0;
        for (const Frame &f : store.frames())
            for (const Label &l : store.labels(f.id)) {
                if (l.source != LabelSource::Model || l.check == ModelCheck::Unverified)
                    continue;
                ++verified;
                const QList<Truth> markers =
                    truth.value(QDir::cleanPath(store.absolutePath(f.path)));
                const bool right =
                    std::any_of(markers.cbegin(), markers.cend(), [&](const Truth &t) {
                        return t.id == l.markerId && iou(t.box, boundingBox(l.corners)) >= 0.5;
                    });
                QVERIFY2(
                    right,
                    qPrintable(QStringLiteral("%1: ID %2").arg(f.displayName).arg(l.markerId)));
            }
        qInfo("%d suggestions, %d checked by the detector", assist.summary().suggestions, verified);
        QVERIFY(verified > 0);
    }
};

QTEST_GUILESS_MAIN(TestMarkerModel)
#include "tst_markermodel.moc"
