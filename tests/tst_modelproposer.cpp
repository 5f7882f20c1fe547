#include "assist/modelproposer.h"
#include "detection/detectorconfig.h"
#include "testsupport.h"

#include <QTemporaryDir>
#include <QTest>

#include <opencv2/imgcodecs.hpp>

using namespace markerlabel;

Q_DECLARE_METATYPE(ModelCheck)

namespace {
// Marker `first` of the RCLL set at (200, 150), 120 px; the rest of the frame is plain grey.
const QRectF kMarkerBox(200, 150, 120, 120);

MarkerSet rcll()
{
    return *MarkerSet::preset(QStringLiteral("rcll"));
}
int idAt(int classIndex)
{
    return rcll().classes().at(classIndex).markerId;
}
Label labelAt(const QRectF &box, int markerId, LabelStatus status,
              LabelSource source = LabelSource::Aruco)
{
    Label l;
    l.id = 99;
    l.markerId = markerId;
    l.corners = {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
    l.box = box;
    l.status = status;
    l.source = source;
    return l;
}
} // namespace

class TestModelProposer : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QString m_image;
    std::unique_ptr<ModelProposer> m_proposer;

private slots:
    void initTestCase()
    {
        QVERIFY(m_dir.isValid());
        m_image = m_dir.filePath(QStringLiteral("frame.png"));
        QVERIFY(cv::imwrite(m_image.toStdString(), test::imageWithMarker(idAt(0), 120, 200, 150)));
        DetectorConfig config;
        config.markers = rcll();
        QString error;
        m_proposer = ModelProposer::create(config, &error);
        QVERIFY2(m_proposer, qPrintable(error));
    }

    // One model detection over the frame (and, for some rows, a label already there): what the
    // frame gets.
    void proposes_data()
    {
        QTest::addColumn<QRectF>("box");
        QTest::addColumn<int>("modelId");
        QTest::addColumn<double>("confidence");
        QTest::addColumn<int>("existingId"); // a label at the marker's place; 0: none
        QTest::addColumn<int>("existingStatus");
        QTest::addColumn<bool>("verifiedOnly");
        QTest::addColumn<int>("suggestions");
        QTest::addColumn<int>("suggestedId");
        QTest::addColumn<ModelCheck>("check");
        QTest::addColumn<QStringList>("flags");
        const QRectF rough = kMarkerBox.adjusted(-9, 6, 7, -5); // a model's box is not exact
        const QRectF empty(420, 300, 100, 100);
        const QStringList sees{QString::fromLatin1(flag::ModelSeesMarker)};
        const QStringList both{QString::fromLatin1(flag::ModelSeesMarker),
                               QString::fromLatin1(flag::ModelDisagrees)};
        const QStringList disagrees{QString::fromLatin1(flag::ModelDisagrees)};
        const int autoStatus = int(LabelStatus::Auto), rejected = int(LabelStatus::Rejected);
        QTest::newRow("same ID read: verified, exact corners")
            << rough << idAt(0) << 0.8 << 0 << autoStatus << false << 1 << idAt(0)
            << ModelCheck::Verified << sees;
        QTest::newRow("another ID read: the detector's ID, flagged")
            << rough << idAt(1) << 0.8 << 0 << autoStatus << false << 1 << idAt(0)
            << ModelCheck::Corrected << both;
        QTest::newRow("nothing read: the model's box, unverified")
            << empty << idAt(1) << 0.8 << 0 << autoStatus << false << 1 << idAt(1)
            << ModelCheck::Unverified << sees;
        QTest::newRow("unverified left out on request")
            << empty << idAt(1) << 0.8 << 0 << autoStatus << true << 0 << 0 << ModelCheck::None
            << sees;
        QTest::newRow("below the threshold: nothing")
            << rough << idAt(0) << 0.3 << 0 << autoStatus << false << 0 << 0 << ModelCheck::None
            << QStringList();
        QTest::newRow("already labelled with that ID: nothing")
            << rough << idAt(0) << 0.9 << idAt(0) << autoStatus << false << 0 << 0
            << ModelCheck::None << QStringList();
        QTest::newRow("labelled with another ID: flagged, no suggestion")
            << rough << idAt(1) << 0.9 << idAt(0) << autoStatus << false << 0 << 0
            << ModelCheck::None << disagrees;
        const QRectF loose = kMarkerBox.adjusted(-100, -100, 100, 100);
        QTest::newRow("loose box around a labelled marker: nothing")
            << loose << idAt(0) << 0.9 << idAt(0) << autoStatus << false << 0 << 0
            << ModelCheck::None << QStringList();
        QTest::newRow("loose box, another ID than the label inside: flagged")
            << loose << idAt(1) << 0.9 << idAt(0) << autoStatus << false << 0 << 0
            << ModelCheck::None << disagrees;
        QTest::newRow("a person rejected a label there: nothing")
            << rough << idAt(1) << 0.9 << idAt(0) << rejected << false << 0 << 0 << ModelCheck::None
            << QStringList();
    }
    void proposes()
    {
        QFETCH(QRectF, box);
        QFETCH(int, modelId);
        QFETCH(double, confidence);
        QFETCH(int, existingId);
        QFETCH(int, existingStatus);
        QFETCH(bool, verifiedOnly);
        QFETCH(int, suggestions);
        QFETCH(int, suggestedId);
        QFETCH(ModelCheck, check);
        QFETCH(QStringList, flags);
        QList<Label> existing;
        if (existingId > 0)
            existing << labelAt(kMarkerBox, existingId, LabelStatus(existingStatus));
        const ProposalOptions options{0.5, verifiedOnly, QStringLiteral("m.onnx"), QString()};
        const FrameProposals p = m_proposer->propose(
            7, m_image, existing, {{modelId, box, confidence, std::nullopt}}, options);
        QVERIFY2(p.error.isEmpty(), qPrintable(p.error));
        QCOMPARE(p.flags, flags);
        QCOMPARE(p.suggestions.size(), suggestions);
        QVERIFY(p.stale.isEmpty());
        if (suggestions == 0)
            return;
        const Label &s = p.suggestions.first();
        QCOMPARE(s.frameId, qint64(7));
        QCOMPARE(s.markerId, suggestedId);
        QCOMPARE(s.classIndex, rcll().classFor(suggestedId)->classIndex);
        QCOMPARE(s.source, LabelSource::Model);
        QCOMPARE(s.status, LabelStatus::Suggested); // never a label without a person
        QCOMPARE(s.check, check);
        QCOMPARE(s.confidence, confidence);
        QCOMPARE(s.model, QStringLiteral("m.onnx"));
        const QRectF expected = check == ModelCheck::Unverified ? box : kMarkerBox;
        const QRectF got = boundingBox(s.corners);
        QVERIFY2(std::abs(got.left() - expected.left()) < 2.5 &&
                     std::abs(got.right() - expected.right()) < 2.5 &&
                     std::abs(got.top() - expected.top()) < 2.5 &&
                     std::abs(got.bottom() - expected.bottom()) < 2.5,
                 qPrintable(QStringLiteral("corners span %1,%2 %3x%4")
                                .arg(got.x())
                                .arg(got.y())
                                .arg(got.width())
                                .arg(got.height())));
    }

    // A marker of the dictionary outside the set looks like ours to a model that cannot read its
    // cells (the camera-like set's foreign markers drew most of a small model's false
    // model_sees_marker flags). The detector reads its code, so the box proposes nothing.
    void aForeignMarkerProposesNothing_data()
    {
        QTest::addColumn<QRectF>("box");
        QTest::addColumn<int>("modelId");
        QTest::newRow("rough box, first ID") << kMarkerBox.adjusted(-9, 6, 7, -5) << idAt(0);
        QTest::newRow("rough box, another ID") << kMarkerBox.adjusted(5, -8, -6, 9) << idAt(9);
        QTest::newRow("loose box") << kMarkerBox.adjusted(-60, -60, 60, 60) << idAt(3);
    }
    void aForeignMarkerProposesNothing()
    {
        QFETCH(QRectF, box);
        QFETCH(int, modelId);
        constexpr int foreignId = 7; // DICT_ARUCO_ORIGINAL, not an RCLL ID
        QVERIFY(!rcll().classFor(foreignId));
        const QString image = m_dir.filePath(QStringLiteral("foreign.png"));
        QVERIFY(cv::imwrite(image.toStdString(), test::imageWithMarker(foreignId, 120, 200, 150)));
        const FrameProposals p = m_proposer->propose(
            8, image, {}, {{modelId, box, 0.9, std::nullopt}}, ProposalOptions{});
        QVERIFY2(p.error.isEmpty(), qPrintable(p.error));
        QCOMPARE(p.suggestions.size(), 0);
        QCOMPARE(p.flags, QStringList());
        // The same box on an empty part of the frame is still a proposal: only the read decides.
        const FrameProposals elsewhere = m_proposer->propose(
            8, image, {}, {{modelId, box.translated(250, 190), 0.9, std::nullopt}},
            ProposalOptions{});
        QCOMPARE(elsewhere.suggestions.size(), 1);
        QCOMPARE(elsewhere.flags, QStringList{QString::fromLatin1(flag::ModelSeesMarker)});
    }

    // A pose model's keypoints (or an OBB model's corners) are the geometry of an unverified
    // proposal; verified ones come first; a second class at the same place is one proposal; an
    // earlier model suggestion is replaced.
    void ordersAndReplaces()
    {
        const QRectF empty(420, 300, 100, 100);
        const Corners tilted{QPointF(430, 310), QPointF(515, 305), QPointF(520, 395),
                             QPointF(425, 398)};
        QList<Detection> detections{
            {idAt(1), empty, 0.95, tilted},
            {idAt(2), empty.adjusted(2, 2, 2, 2), 0.7, std::nullopt}, // same place, less sure
            {idAt(0), kMarkerBox, 0.6, std::nullopt},
        };
        const Label earlier =
            labelAt(empty, idAt(3), LabelStatus::Suggested, LabelSource::Model); // last run's
        const FrameProposals p = m_proposer->propose(
            3, m_image, {earlier}, detections, ProposalOptions{0.5, false, "m.onnx", QString()});
        QCOMPARE(p.stale, QList<qint64>{earlier.id});
        QCOMPARE(p.suggestions.size(), 2);
        QCOMPARE(p.suggestions[0].check, ModelCheck::Verified);
        QCOMPARE(p.suggestions[0].markerId, idAt(0));
        QCOMPARE(p.suggestions[1].check, ModelCheck::Unverified);
        QCOMPARE(p.suggestions[1].markerId, idAt(1));
        QCOMPARE(p.suggestions[1].corners, tilted);
        QCOMPARE(p.verified, 1);
        QCOMPARE(p.unverified, 1);
    }

    void namesAnUnreadableFrame()
    {
        const QString missing = m_dir.filePath(QStringLiteral("gone.png"));
        const FrameProposals p = m_proposer->propose(
            1, missing, {}, {{idAt(0), kMarkerBox, 0.9, std::nullopt}}, ProposalOptions{});
        QVERIFY(p.error.contains(missing));
        QVERIFY(p.suggestions.isEmpty());
    }
};

QTEST_GUILESS_MAIN(TestModelProposer)
#include "tst_modelproposer.moc"
