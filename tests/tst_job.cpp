// The one job shape, through the real jobs: import and export (annotate and sweep have their
// own tests). Progress while running, a result after finished(), cancel, and errors.
#include "exportfixture.h"
#include "jobs/exportjob.h"
#include "jobs/importjob.h"
#include "testsupport.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestJob : public QObject
{
    Q_OBJECT
private slots:
    void importAddsFramesOnceWithProgress()
    {
        QTemporaryDir dir;
        test::makeDemo(dir.filePath("demo"));
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        ImportJob job(&store, {dir.filePath("demo")});
        QSignalSpy progress(&job, &Job::progress);
        QCOMPARE(job.title(), QStringLiteral("Importing"));
        QVERIFY(test::runToEnd(job));
        QVERIFY2(!job.hasFailed(), qPrintable(job.errorString()));
        QVERIFY(!job.isRunning());
        QVERIFY(job.outcome().added > 0);
        QCOMPARE(int(store.frames().size()), job.outcome().added);
        QVERIFY(!progress.isEmpty());
        // Again: every frame is known, nothing is added twice.
        ImportJob again(&store, {dir.filePath("demo")});
        QVERIFY(test::runToEnd(again));
        QCOMPARE(again.outcome().added, 0);
        QCOMPARE(int(store.frames().size()), job.outcome().added);
    }

    void importNamesABadInput()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        ImportJob job(&store, {dir.filePath("missing-folder")});
        QVERIFY(test::runToEnd(job));
        QCOMPARE(job.outcome().added, 0);
        QCOMPARE(job.outcome().result.problems.size(), 1);
        QVERIFY(job.outcome().result.problems.first().file.contains("missing-folder"));
    }

    void exportWritesAndRemembersSplits()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        ExportOptions options;
        options.outDir = dir.filePath("ds");
        ExportJob job(&store, options);
        QSignalSpy progress(&job, &Job::progress);
        QVERIFY(test::runToEnd(job));
        QVERIFY2(!job.hasFailed(), qPrintable(job.errorString()));
        QVERIFY(job.outcome().written);
        QVERIFY(QFileInfo::exists(dir.filePath("ds/data.yaml")));
        QVERIFY(!progress.isEmpty());
        int withSplit = 0;
        for (const Frame &f : store.frames())
            withSplit += f.split.isEmpty() ? 0 : 1;
        QCOMPARE(withSplit, job.outcome().summary.images);
    }

    // Cancelled at its first progress: the job ends, says so, and what it wrote is listed as
    // a partial dataset (the export's own message).
    void exportCancels()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        ExportOptions options;
        options.outDir = dir.filePath("ds");
        options.augment = 3; // enough files that the cancel lands before the end
        ExportJob job(&store, options);
        connect(&job, &Job::progress, &job, [&job](int done, int) {
            if (done >= 1)
                job.cancel();
        });
        QVERIFY(test::runToEnd(job));
        QVERIFY(job.isCancelled());
        QVERIFY(job.hasFailed());
        QVERIFY2(job.errorString().contains("cancelled"), qPrintable(job.errorString()));
        QVERIFY(!job.outcome().written);
        QVERIFY(job.outcome().summary.cancelled);
    }

    void exportFailureIsTheError()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        QVERIFY(QDir().mkpath(dir.filePath("taken")));
        test::writeBytes(dir.filePath("taken/something.txt"), "not an export");
        ExportOptions options;
        options.outDir = dir.filePath("taken");
        ExportJob job(&store, options);
        QVERIFY(test::runToEnd(job));
        QVERIFY(job.hasFailed());
        QVERIFY2(job.errorString().contains("taken"), qPrintable(job.errorString()));
        QVERIFY(QFileInfo::exists(dir.filePath("taken/something.txt")));
    }
};

QTEST_GUILESS_MAIN(TestJob)
#include "tst_job.moc"
