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
        m_store.addFrames(Importer({}).collect({m_dir.filePath("demo")}).frames);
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
};

QTEST_GUILESS_MAIN(TestNeighbourSuggester)
#include "tst_neighboursuggester.moc"
