#include "evaluation/matching.h"
#include "jobs/annotatejob.h"
#include "media/importer.h"
#include "testsupport.h"

#include <QSet>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/core/utility.hpp>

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
        // Frames in parallel run OpenCV's own loops serially; one worker keeps them, and the
        // setting is OpenCV's again afterwards.
        const int openCvThreads = cv::getNumThreads();
        QSet<int> openCvThreadsDuring;
        connect(&job, &AnnotateJob::progress, this, [&](int done, int) {
            openCvThreadsDuring.insert(done > 0 ? cv::getNumThreads() : 0);
        });
        job.start();
        QVERIFY(finished.wait(60000));
        openCvThreadsDuring.remove(0);
        QCOMPARE(openCvThreadsDuring, QSet<int>{threads >= 2 ? 1 : openCvThreads});
        QCOMPARE(cv::getNumThreads(), openCvThreads);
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

    // Flags against the demo's ground truth, the whole pipeline (robust passes, sequences,
    // neighbours): a frame where a marker is missing from the automatic labels is a failure and
    // must be flagged needs_review; a sharp frame whose markers are all labelled (or that has none
    // and nothing marker-like) is clean and should not be.
    void flagsFindTheFailuresAndSpareCleanFrames_data()
    {
        QTest::addColumn<quint64>("seed");
        QTest::addColumn<bool>("failuresLeft"); // frames no pass reads, whose flags are tested
        // (From the restored squares and the disc's deconvolution until the restored half
        // images' reads with the 13 px window only, every frame of seed 1 was read in full; now
        // two large blurred markers, 94 and 159 px, are not.)
#ifndef MARKERLABEL_SANITIZED // a memory error shows on one demo set as well as on three
        QTest::addRow("seed 1") << quint64(1) << true; // the README's table: seeds 1-3
        QTest::addRow("seed 2") << quint64(2) << true;
#endif
        QTest::addRow("seed 3") << quint64(3) << true;
    }
    void flagsFindTheFailuresAndSpareCleanFrames()
    {
        QFETCH(quint64, seed);
        QFETCH(bool, failuresLeft);
        QTemporaryDir dir;
        const QList<DemoFrame> demo = test::makeDemo(dir.filePath("demo"), true, seed);
        ProjectStore store;
        QVERIFY(store.open(dir.filePath("flags.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        test::addImported(store, {dir.filePath("demo")});
        AnnotateJob job(&store, rcllDetector(), store.framesToAnnotate(false), 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QVERIFY(finished.wait(120000));
        QHash<QString, Frame> byName;
        for (const Frame &f : store.frames())
            byName.insert(f.displayName, f);
        const QHash<qint64, QList<Label>> labels = store.labelsByFrame();
        int failures = 0, flaggedFailures = 0, clean = 0, flaggedClean = 0, blurredComplete = 0,
            flaggedBlurredComplete = 0;
        QMap<QString, int> cleanReasons;
        for (const DemoFrame &truth : demo) {
            const Frame f = byName.value(truth.file);
            QVERIFY2(f.id, qPrintable(truth.file));
            bool complete = true;
            for (const DemoMarker &m : truth.markers) {
                if (!m.whitelisted)
                    continue;
                bool found = false;
                for (const Label &l : labels.value(f.id))
                    found |= l.status == LabelStatus::Auto && l.markerId == m.id &&
                             iou(l.box, boundingBox(m.corners)) >= 0.5;
                complete &= found;
            }
            const bool flagged = f.flags.contains(QLatin1String(flag::NeedsReview));
            if (!complete) {
                ++failures;
                flaggedFailures += flagged;
                if (!flagged)
                    qInfo("unflagged failure %s (%s, sharpness %.0f): %s", qPrintable(truth.file),
                          qPrintable(truth.condition), f.sharpness, qPrintable(f.flags.join(',')));
            } else if (truth.condition == QLatin1String("sharp") ||
                       truth.condition == QLatin1String("negative")) {
                ++clean;
                flaggedClean += flagged;
                if (flagged)
                    for (const QString &reason : f.flags)
                        ++cleanReasons[reason];
            } else {
                ++blurredComplete;
                flaggedBlurredComplete += flagged;
            }
        }
        QStringList reasons;
        for (auto it = cleanReasons.cbegin(); it != cleanReasons.cend(); ++it)
            reasons << QStringLiteral("%1 %2").arg(it.key()).arg(it.value());
        qInfo("flagged: %d of %d failures; %d of %d clean frames (%s); %d of %d complete blurred "
              "frames",
              flaggedFailures, failures, flaggedClean, clean, qPrintable(reasons.join(", ")),
              flaggedBlurredComplete, blurredComplete);
        QCOMPARE(failures >= 1, failuresLeft);
        QVERIFY2(flaggedFailures >= failures - 1, "every failure but at most one is flagged");
        QVERIFY2(flaggedClean * 10 <= clean, "at most one clean frame in ten is flagged");
        // Blurred frames read in full are hard examples, not review work.
        QVERIFY(blurredComplete >= 20);
        QVERIFY2(flaggedBlurredComplete * 10 <= blurredComplete,
                 "at most one complete blurred frame in ten is flagged");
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
            // Every frame detected before the cancel is in the store (written in batches).
            QCOMPARE(store.counts().done, job.summary().processed);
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
        test::writeBytes(m_dir.filePath("bad/fine.png"),
                         test::encode(test::imageWithMarker(121, 100, 50, 50), ".png"));
        QVERIFY(store.open(m_dir.filePath("bad.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        test::addImported(store, {m_dir.filePath("bad")});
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
        QVERIFY(store.open(m_dir.filePath("empty.mlproj"), ProjectStore::OpenMode::CreateIfMissing,
                           nullptr));
        AnnotateJob job(&store, rcllDetector(), {}, 2);
        QSignalSpy finished(&job, &AnnotateJob::finished);
        job.start();
        QCOMPARE(finished.size(), 1);
        QCOMPARE(job.summary().processed, 0);
    }
};

QTEST_GUILESS_MAIN(TestAnnotateJob)
#include "tst_annotatejob.moc"
