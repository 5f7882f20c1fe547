#include "jobs/annotatejob.h"
#include "media/importer.h"
#include "review/neighboursuggester.h"
#include "testsupport.h"

#include <QDir>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestNeighbourSuggester : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;
    QList<DemoFrame> m_demo;

    int propagated(QList<Label> *out = nullptr)
    {
        int n = 0;
        for (const QList<Label> &labels : m_store.labelsByFrame())
            for (const Label &l : labels)
                if (l.source == LabelSource::Propagated) {
                    ++n;
                    if (out)
                        out->append(l);
                }
        return n;
    }

private slots:
    void initTestCase()
    {
        m_demo = test::makeDemo(m_dir.filePath("demo"), true);
        QVERIFY(m_store.open(m_dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                             nullptr));
        m_store.setMarkerSet(*MarkerSet::preset("rcll"));
        test::addImported(m_store, {m_dir.filePath("demo")});
        DetectorConfig config;
        config.markers = *MarkerSet::preset("rcll");
        // OpenCV's defaults leave gaps in both demo sequences to fill; the robust passes close
        // most of them (tst_annotatejob measures suggestions after those).
        config.passes = QStringLiteral("default");
        AnnotateJob job(&m_store, FrameDetector::create(config, nullptr),
                        m_store.framesToAnnotate(false), 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start(); // runs the suggester at the end
        QVERIFY(finished.wait(60000));
        QVERIFY(job.summary().suggestions > 0);
    }

    // Every suggestion sits on a real marker of that ID (the demo's ground truth).
    void suggestionsAreRight()
    {
        QHash<QString, DemoFrame> truth;
        for (const DemoFrame &f : m_demo)
            truth.insert(f.file, f);
        QHash<qint64, Frame> frames;
        for (const Frame &f : m_store.frames())
            frames.insert(f.id, f);
        QList<Label> suggestions;
        QVERIFY(propagated(&suggestions) > 0);
        for (const Label &s : suggestions) {
            QCOMPARE(s.status, LabelStatus::Suggested);
            const Frame &f = frames.value(s.frameId);
            QVERIFY(f.sequenceId > 0);
            bool right = false;
            for (const DemoMarker &m : truth.value(f.displayName).markers)
                right |= m.id == s.markerId && iou(s.box, boundingBox(m.corners)) >= 0.5;
            QVERIFY2(
                right,
                qPrintable(
                    QStringLiteral("%1: %2 (%3)").arg(f.displayName).arg(s.markerId).arg(s.pass)));
        }
    }

    void rerunReplacesAndRespectsPeople()
    {
        const int before = propagated();
        QString error;
        NeighbourSuggester::run(&m_store, &error);
        QVERIFY(error.isEmpty());
        QCOMPARE(propagated(), before); // replaced, not added twice
        // A person reviews a gap frame: it gets no suggestion on the next run.
        QList<Label> suggestions;
        propagated(&suggestions);
        const qint64 frameId = suggestions.first().frameId;
        for (const Label &l : m_store.labels(frameId))
            if (l.source == LabelSource::Propagated)
                QVERIFY(m_store.deleteLabel(l.id));
        QVERIFY(m_store.setReviewState(frameId, ReviewState::Reviewed));
        NeighbourSuggester::run(&m_store, &error);
        for (const Label &l : m_store.labels(frameId))
            QVERIFY(l.source != LabelSource::Propagated);
        QVERIFY(propagated() < before);
    }

    // Many gaps at once (more suggestions than one block of decoded images holds): each frame
    // gets its own markers, where the neighbours put them. The images do not exist, so nothing
    // is tracked and every suggestion is the interpolation; an unreadable image is no error.
    void manyGapsEachGetTheirOwnSuggestions()
    {
        ProjectStore store;
        QVERIFY(store.open(m_dir.filePath("gaps.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        const MarkerSet rcll = *MarkerSet::preset("rcll");
        store.setMarkerSet(rcll);
        const QList<int> ids = rcll.whitelist();
        // Labels on frames 0, 4 and 8, moving 10 px a frame: 6 gap frames, 168 suggestions.
        constexpr int kFrames = 9, kStep = 4;
        auto cornerOf = [](int marker, int frame) {
            return QPointF(40 * marker + 10 * frame, 30 + 5 * marker);
        };
        QList<NewFrame> added;
        for (int i = 0; i < kFrames; ++i)
            added.append({m_dir.filePath(QStringLiteral("missing/f%1.jpg").arg(i)),
                          QStringLiteral("f%1.jpg").arg(i), QStringLiteral("missing"), i});
        QCOMPARE(store.addFrames(added), kFrames);
        const QList<Frame> frames = store.frames();
        QList<SequenceAssignment> sequence;
        QList<FrameDetection> detections;
        for (int i = 0; i < kFrames; ++i) {
            sequence.append({frames[i].id, 1, i});
            FrameDetection d;
            d.frameId = frames[i].id;
            d.ok = true;
            d.width = 1280;
            d.height = 720;
            for (int m = 0; i % kStep == 0 && m < ids.size(); ++m) {
                Label l;
                l.frameId = d.frameId;
                l.markerId = ids[m];
                l.classIndex = rcll.classFor(ids[m])->classIndex;
                const QPointF at = cornerOf(m, i);
                l.corners = {at, at + QPointF(12, 0), at + QPointF(12, 12), at + QPointF(0, 12)};
                l.box = boundingBox(l.corners);
                l.source = LabelSource::Aruco;
                l.status = LabelStatus::Auto;
                d.labels.append(l);
            }
            detections.append(d);
        }
        QVERIFY(store.saveDetections(detections));
        QVERIFY(store.setSequences(sequence));
        QString error;
        const SuggestionSummary summary = NeighbourSuggester::run(&store, &error);
        QVERIFY2(error.isEmpty(), qPrintable(error));
        QCOMPARE(summary.suggestions, 6 * int(ids.size()));
        for (int i = 0; i < kFrames; ++i) {
            if (i % kStep == 0)
                continue;
            const QList<Label> labels = store.labels(frames[i].id);
            QCOMPARE(labels.size(), ids.size());
            for (const Label &l : labels) {
                QCOMPARE(l.source, LabelSource::Propagated);
                QCOMPARE(l.pass, QStringLiteral("interpolated"));
                const int m = int(ids.indexOf(l.markerId));
                QVERIFY(m >= 0);
                QCOMPARE(l.corners[0], cornerOf(m, i));
            }
        }
    }
};

QTEST_GUILESS_MAIN(TestNeighbourSuggester)
#include "tst_neighboursuggester.moc"
