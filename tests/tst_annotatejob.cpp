#include "jobs/annotatejob.h"
#include "media/importer.h"
#include "testsupport.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
std::shared_ptr<const FrameDetector> rcllDetector()
{
    DetectorConfig config;
    config.markers = *MarkerSet::preset("rcll");
    return FrameDetector::create(config, nullptr);
}
} // namespace

class TestAnnotateJob : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_demo;

    void importDemo(ProjectStore &store, const QString &name)
    {
        QVERIFY(store.open(m_dir.filePath(name), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const ImportResult imported = Importer({}).collect({m_dir.filePath("demo")});
        QCOMPARE(imported.frames.size(), m_demo.size());
        QCOMPARE(store.addFrames(imported.frames), int(m_demo.size()));
    }

private slots:
    void initTestCase() { m_demo = test::makeDemo(m_dir.filePath("demo")); }

    void annotatesEveryFrameAndFindsSequences_data()
    {
        QTest::addColumn<int>("threads");
        QTest::newRow("one thread") << 1;
        QTest::newRow("two threads") << 2;
    }
    void annotatesEveryFrameAndFindsSequences()
    {
        QFETCH(int, threads);
        ProjectStore store;
        importDemo(store, QStringLiteral("all-%1.mlproj").arg(threads));
        AnnotateJob job(&store, rcllDetector(), store.framesToAnnotate(false), threads);
        QSignalSpy progress(&job, &AnnotateJob::progress);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QVERIFY(finished.wait(60000));
        const AnnotateSummary summary = job.summary();
        QCOMPARE(summary.processed, int(m_demo.size()));
        QCOMPARE(summary.failed, 0);
        QVERIFY(!summary.cancelled);
        QCOMPARE(progress.last().at(0).toInt(), int(m_demo.size()));
        const ProjectCounts counts = store.counts();
        QCOMPARE(counts.done, int(m_demo.size()));
        QCOMPARE(counts.labels, summary.labels + summary.suggestions); // detected, then propagated
        QVERIFY(counts.labels > 0);
        QCOMPARE(counts.sequences, 2); // the two camera passes, not the numbered stills
        for (const Frame &f : store.frames()) {
            QCOMPARE(f.sequenceId > 0, !f.displayName.startsWith("stills/"));
            QVERIFY(f.sharpness >= 0);
        }
    }

    void cancelThenResumeFinishesWithoutRedoing()
    {
        ProjectStore store;
        importDemo(store, "cancel.mlproj");
        {
            AnnotateJob job(&store, rcllDetector(), store.framesToAnnotate(false), 1);
            QSignalSpy finished(&job, &AnnotateJob::finished);
            connect(&job, &AnnotateJob::progress, &job, [&job](int done, int) {
                if (done >= 3)
                    job.cancel();
            });
            job.start();
            QVERIFY(finished.wait(60000));
            QVERIFY(job.summary().cancelled);
        }
        const int doneBefore = store.counts().done;
        QVERIFY(doneBefore >= 3);
        QVERIFY(doneBefore < m_demo.size());
        QCOMPARE(store.counts().sequences, 0); // not built from a partial run
        const QList<Frame> rest = store.framesToAnnotate(false);
        QCOMPARE(rest.size(), m_demo.size() - doneBefore);
        AnnotateJob resume(&store, rcllDetector(), rest, 2);
        QSignalSpy finished(&resume, &AnnotateJob::finished);
        resume.start();
        QVERIFY(finished.wait(60000));
        QCOMPARE(resume.summary().processed, int(rest.size()));
        QCOMPARE(store.counts().done, int(m_demo.size()));
        QCOMPARE(store.counts().sequences, 2);
    }

    void failuresAreCountedAndNamed()
    {
        ProjectStore store;
        QDir().mkpath(m_dir.filePath("bad"));
        test::writeBytes(m_dir.filePath("bad/zero.jpg"), QByteArray());
        test::writeBytes(m_dir.filePath("bad/fine.png"), test::encode(test::imageWithMarker(121, 100, 50, 50), ".png"));
        QVERIFY(store.open(m_dir.filePath("bad.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.addFrames(Importer({}).collect({m_dir.filePath("bad")}).frames);
        AnnotateJob job(&store, rcllDetector(), store.framesToAnnotate(false), 2);
        QSignalSpy failed(&job, &AnnotateJob::frameFailed);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QVERIFY(finished.wait(60000));
        QCOMPARE(failed.size(), 1);
        QCOMPARE(failed[0][0].toString(), QStringLiteral("zero.jpg"));
        QVERIFY(failed[0][1].toString().contains("empty"));
        QCOMPARE(job.summary().processed, 1);
        QCOMPARE(job.summary().labels, 1);
        QCOMPARE(store.counts().failed, 1);
    }

    void emptyJobFinishesAtOnce()
    {
        ProjectStore store;
        QVERIFY(store.open(m_dir.filePath("empty.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        AnnotateJob job(&store, rcllDetector(), {}, 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QCOMPARE(finished.size(), 1);
        QCOMPARE(job.summary().processed, 0);
    }
};

QTEST_GUILESS_MAIN(TestAnnotateJob)
#include "tst_annotatejob.moc"
