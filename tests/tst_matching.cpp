#include "evaluation/matching.h"

#include <QRandomGenerator>
#include <QTest>

#include <algorithm>
#include <cmath>

using namespace markerlabel;

Q_DECLARE_METATYPE(QList<markerlabel::GroundTruthMarker>)
Q_DECLARE_METATYPE(QList<markerlabel::Detection>)
Q_DECLARE_METATYPE(markerlabel::MatchCounts)

namespace {
QRectF at(double x)
{
    return QRectF(x, 0, 10, 10);
}
// The rule as written in the CONTEXT, scanning every marker for every detection: the reference
// the indexed matcher must agree with.
MatchCounts reference(const QList<GroundTruthMarker> &truth, QList<Detection> detections,
                      double threshold)
{
    QList<Detection> unique;
    for (const Detection &d : std::as_const(detections))
        if (d.confidence >= threshold && !unique.contains(d))
            unique.append(d);
    std::stable_sort(unique.begin(), unique.end(), [](const Detection &a, const Detection &b) {
        return a.confidence > b.confidence;
    });
    MatchCounts c;
    c.groundTruth = int(truth.size());
    c.detections = int(unique.size());
    QList<bool> taken(truth.size(), false);
    for (const Detection &d : std::as_const(unique)) {
        qsizetype best = -1;
        double bestIou = -1;
        for (qsizetype i = 0; i < truth.size(); ++i)
            if (!taken[i] && iou(d.box, truth[i].box) >= 0.5 &&
                iou(d.box, truth[i].box) > bestIou) {
                bestIou = iou(d.box, truth[i].box);
                best = i;
            }
        if (best < 0) {
            ++c.falseDetections;
            continue;
        }
        taken[best] = true;
        ++(truth[best].markerId == d.markerId ? c.correct : c.wrongId);
    }
    c.missed = int(std::count(taken.cbegin(), taken.cend(), false));
    return c;
}

MatchCounts counts(int correct, int wrong, int falseDet, int missed, int gt, int det)
{
    MatchCounts c;
    c.correct = correct;
    c.wrongId = wrong;
    c.falseDetections = falseDet;
    c.missed = missed;
    c.groundTruth = gt;
    c.detections = det;
    return c;
}
} // namespace

class TestMatching : public QObject
{
    Q_OBJECT
private slots:
    // Hand-computed cases for the matching rule.
    void matchFrame_data()
    {
        QTest::addColumn<QList<GroundTruthMarker>>("truth");
        QTest::addColumn<QList<Detection>>("detections");
        QTest::addColumn<double>("threshold");
        QTest::addColumn<MatchCounts>("expected");
        QTest::newRow("one right")
            << QList<GroundTruthMarker>{{101, at(0)}} << QList<Detection>{{101, at(1), 0.9}} << 0.5
            << counts(1, 0, 0, 0, 1, 1);
        QTest::newRow("wrong id") << QList<GroundTruthMarker>{{101, at(0)}}
                                  << QList<Detection>{{102, at(0), 0.9}} << 0.5
                                  << counts(0, 1, 0, 0, 1, 1);
        QTest::newRow("below threshold")
            << QList<GroundTruthMarker>{{101, at(0)}} << QList<Detection>{{101, at(0), 0.4}} << 0.5
            << counts(0, 0, 0, 1, 1, 0);
        QTest::newRow("iou too low")
            << QList<GroundTruthMarker>{{101, at(0)}} << QList<Detection>{{101, at(5), 0.9}} << 0.3
            << counts(0, 0, 1, 1, 1, 1); // IoU 50/150 = 0.33
        QTest::newRow("double detection") << QList<GroundTruthMarker>{{101, at(0)}}
                                          << QList<Detection>{{101, at(0), 0.9}, {101, at(1), 0.8}}
                                          << 0.5 << counts(1, 0, 1, 0, 1, 2);
        // The more confident detection takes the marker, whatever its ID; the other is false.
        QTest::newRow("confidence order") << QList<GroundTruthMarker>{{101, at(0)}}
                                          << QList<Detection>{{101, at(0), 0.6}, {102, at(0), 0.9}}
                                          << 0.5 << counts(0, 1, 1, 0, 1, 2);
        // Each detection takes the unmatched marker with the highest IoU.
        QTest::newRow("best iou") << QList<GroundTruthMarker>{{101, at(0)}, {102, at(4)}}
                                  << QList<Detection>{{102, at(3), 0.9}, {101, at(0), 0.8}} << 0.5
                                  << counts(2, 0, 0, 0, 2, 2);
        QTest::newRow("exact duplicates once")
            << QList<GroundTruthMarker>{{101, at(0)}}
            << QList<Detection>{{101, at(0), 0.9}, {101, at(0), 0.9}} << 0.5
            << counts(1, 0, 0, 0, 1, 1);
        QTest::newRow("empty frame")
            << QList<GroundTruthMarker>{} << QList<Detection>{{101, at(0), 0.9}} << 0.5
            << counts(0, 0, 1, 0, 0, 1);
        QTest::newRow("nothing") << QList<GroundTruthMarker>{{101, at(0)}} << QList<Detection>{}
                                 << 0.5 << counts(0, 0, 0, 1, 1, 0);
    }
    void matchFrame()
    {
        QFETCH(QList<GroundTruthMarker>, truth);
        QFETCH(QList<Detection>, detections);
        QFETCH(double, threshold);
        QFETCH(MatchCounts, expected);
        const MatchCounts got = markerlabel::matchFrame(truth, detections, threshold);
        QCOMPARE(got.correct, expected.correct);
        QCOMPARE(got.wrongId, expected.wrongId);
        QCOMPARE(got.falseDetections, expected.falseDetections);
        QCOMPARE(got.missed, expected.missed);
        QCOMPARE(got.groundTruth, expected.groundTruth);
        QCOMPARE(got.detections, expected.detections);
    }

    void rates_data()
    {
        QTest::addColumn<MatchCounts>("c");
        QTest::addColumn<double>("recognition");
        QTest::addColumn<double>("misidentification");
        QTest::newRow("paper-like") << counts(7, 1, 2, 2, 10, 10) << 0.7 << 0.3;
        QTest::newRow("no ground truth") << counts(0, 0, 3, 0, 0, 3) << 0.0 << 1.0;
        QTest::newRow("no detections") << counts(0, 0, 0, 4, 4, 0) << 0.0 << 0.0;
    }
    void rates()
    {
        QFETCH(MatchCounts, c);
        QFETCH(double, recognition);
        QFETCH(double, misidentification);
        QCOMPARE(c.recognitionRate(), recognition);
        QCOMPARE(c.misidentificationRate(), misidentification);
    }

    // Random frames, crowded with overlapping boxes of many sizes and duplicates: the matcher that
    // looks only at neighbouring markers counts exactly what the full scan counts.
    void indexedMatchingAgreesWithTheFullScan()
    {
        QRandomGenerator rng(12);
        for (int round = 0; round < 300; ++round) {
            QList<GroundTruthMarker> truth;
            QList<Detection> detections;
            const int markers = rng.bounded(0, 40), dets = rng.bounded(0, 120);
            auto box = [&] {
                const double w = 1 + rng.bounded(60.0);
                return QRectF(rng.bounded(200.0), rng.bounded(200.0), w,
                              w * (0.5 + rng.bounded(1.0)));
            };
            for (int i = 0; i < markers; ++i)
                truth.append({rng.bounded(3), box()});
            for (int i = 0; i < dets; ++i) {
                QRectF b = truth.isEmpty() || rng.bounded(3) == 0
                               ? box()
                               : truth[rng.bounded(qsizetype(truth.size()))].box;
                b.translate(rng.bounded(8.0) - 4, rng.bounded(8.0) - 4);
                b.setWidth(b.width() * (0.7 + rng.bounded(0.6)));
                detections.append({rng.bounded(3), b,
                                   std::round(rng.bounded(1.0) * 10) / 10}); // ties in confidence
                if (rng.bounded(5) == 0)
                    detections.append(detections.last()); // an exact duplicate
            }
            for (double threshold : {0.0, 0.5}) {
                const MatchCounts fast = markerlabel::matchFrame(truth, detections, threshold);
                const MatchCounts slow = reference(truth, detections, threshold);
                QCOMPARE(fast.correct, slow.correct);
                QCOMPARE(fast.wrongId, slow.wrongId);
                QCOMPARE(fast.falseDetections, slow.falseDetections);
                QCOMPARE(fast.missed, slow.missed);
                QCOMPARE(fast.detections, slow.detections);
            }
        }
    }

    void iouOfBoxes()
    {
        QCOMPARE(iou(at(0), at(0)), 1.0);
        QCOMPARE(iou(at(0), at(20)), 0.0);
        QVERIFY(std::abs(iou(at(0), at(5)) - 50.0 / 150.0) < 1e-12);
    }
};

QTEST_GUILESS_MAIN(TestMatching)
#include "tst_matching.moc"
