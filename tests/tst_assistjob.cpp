// Model-assisted labelling through the real job: the model runs through OpenCV DNN (the tiny
// models give known outputs; the committed trained model is measured in tst_markermodel), its
// proposals land as suggestions, the cache makes a second run free, and nothing a model
// proposes reaches an export before a person accepts it.
#include "exportfixture.h"
#include "jobs/assistjob.h"
#include "jobs/exportjob.h"
#include "testsupport.h"

#include <QDirIterator>
#include <QFileInfo>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

Q_DECLARE_METATYPE(AssistFrames)

namespace {
const QString kTinyModel = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_yolo.onnx");

QList<Label> modelSuggestions(const ProjectStore &store)
{
    QList<Label> found;
    for (const QList<Label> &labels : store.labelsByFrame())
        for (const Label &l : labels)
            if (l.source == LabelSource::Model && l.status == LabelStatus::Suggested)
                found << l;
    return found;
}

// Every label line of a dataset, by file name.
QMap<QString, QByteArray> labelFiles(const QString &dataset)
{
    QMap<QString, QByteArray> files;
    QDirIterator it(dataset + QStringLiteral("/labels"), {QStringLiteral("*.txt")}, QDir::Files,
                    QDirIterator::Subdirectories);
    while (it.hasNext()) {
        QFile f(it.next());
        if (f.open(QIODevice::ReadOnly))
            files.insert(QDir(dataset).relativeFilePath(f.fileName()), f.readAll());
    }
    return files;
}

int lineCount(const QMap<QString, QByteArray> &files)
{
    int lines = 0;
    for (const QByteArray &text : files)
        lines += int(text.count('\n'));
    return lines;
}

bool exportTo(ProjectStore &store, const QString &out)
{
    ExportOptions options;
    options.outDir = out;
    options.include = IncludeMode::All;
    options.includeFlagged = true;
    options.negatives = 1.0;
    ExportJob job(&store, options);
    return test::runToEnd(job) && !job.hasFailed();
}
} // namespace

class TestAssistJob : public QObject
{
    Q_OBJECT
private slots:
    // The tiny model sees one marker (two classes at one place) in every frame: each frame the
    // detector has not labelled there gets one suggestion; the second run infers nothing and
    // replaces the first run's suggestions instead of adding to them.
    void cachesInferenceAndReplacesSuggestions()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        AssistRequest request;
        request.model = kTinyModel;
        request.frames = AssistFrames::All;
        AssistJob first(&store, request);
        QVERIFY(test::runToEnd(first));
        QVERIFY2(!first.hasFailed(), qPrintable(first.errorString()));
        const AssistSummary a = first.summary();
        QVERIFY(a.frames > 10);
        QCOMPARE(a.inferred, a.frames);
        QCOMPARE(a.cached, 0);
        QCOMPARE(a.failed, 0);
        QVERIFY(a.suggestions > 0);
        QVERIFY(a.suggestions <= a.frames); // one place per frame, the surer class only
        QCOMPARE(a.verified + a.corrected + a.unverified, a.suggestions);
        QCOMPARE(a.modelName, QStringLiteral("tiny_yolo.onnx"));
        const QList<Label> made = modelSuggestions(store);
        QCOMPARE(int(made.size()), a.suggestions);
        for (const Label &l : made) {
            QCOMPARE(l.model, QStringLiteral("tiny_yolo.onnx"));
            QVERIFY(qAbs(l.confidence - 0.9) < 1e-4 || l.check == ModelCheck::Corrected);
            const std::optional<Frame> f = store.frame(l.frameId);
            QVERIFY(f->flags.contains(QLatin1String(flag::ModelSeesMarker)));
            QVERIFY(f->flags.contains(QLatin1String(flag::NeedsReview)));
        }
        QSet<qint64> framesWithSuggestions;
        for (const Label &l : made)
            framesWithSuggestions << l.frameId;
        const QList<qint64> filtered =
            store.frameIds(FrameFilter::ModelSuggestions, FrameSort::ImportOrder);
        QCOMPARE(QSet<qint64>(filtered.cbegin(), filtered.cend()), framesWithSuggestions);

        AssistJob second(&store, request);
        QVERIFY(test::runToEnd(second));
        QVERIFY2(!second.hasFailed(), qPrintable(second.errorString()));
        QCOMPARE(second.summary().inferred, 0);
        QCOMPARE(second.summary().cached, a.frames);
        QCOMPARE(second.summary().suggestions, a.suggestions);
        QCOMPARE(int(modelSuggestions(store).size()), a.suggestions);

        // A higher threshold than the tiny model's 0.9: still no inference, and the first
        // runs' suggestions and flags are gone.
        request.confidence = 0.95;
        AssistJob strict(&store, request);
        QVERIFY(test::runToEnd(strict));
        QVERIFY2(!strict.hasFailed(), qPrintable(strict.errorString()));
        QCOMPARE(strict.summary().inferred, 0);
        QCOMPARE(strict.summary().suggestions, 0);
        QVERIFY(modelSuggestions(store).isEmpty());
        for (const Frame &f : store.frames())
            QVERIFY(!f.flags.contains(QLatin1String(flag::ModelSeesMarker)));
    }

    // Inference on two threads (each its own network) proposes exactly what one thread does, on
    // the same frames, and the summary counts them alike.
    void twoThreadsProposeWhatOneDoes()
    {
        QTemporaryDir dir;
        const QString one = dir.filePath("one.mlproj"), two = dir.filePath("two.mlproj");
        {
            ProjectStore store;
            QVERIFY(test::makeReviewedProject(dir.path(), one, store));
        }
        QVERIFY(QFile::copy(one, two));
        QList<std::tuple<QString, int, QString, float, int>> proposed[2];
        AssistSummary summaries[2];
        for (int jobs : {1, 2}) {
            ProjectStore store;
            QVERIFY(
                store.open(jobs == 1 ? one : two, ProjectStore::OpenMode::OpenExisting, nullptr));
            AssistRequest request;
            request.model = kTinyModel;
            request.frames = AssistFrames::All;
            request.jobs = jobs;
            AssistJob job(&store, request);
            QVERIFY(test::runToEnd(job));
            QVERIFY2(!job.hasFailed(), qPrintable(job.errorString()));
            summaries[jobs - 1] = job.summary();
            for (const Label &l : modelSuggestions(store)) {
                QString corners;
                for (const QPointF &c : l.corners)
                    corners += QStringLiteral("%1,%2 ").arg(c.x(), 0, 'f', 2).arg(c.y(), 0, 'f', 2);
                proposed[jobs - 1] << std::tuple{store.frame(l.frameId)->displayName, l.markerId,
                                                 corners, float(l.confidence), int(l.check)};
            }
            std::sort(proposed[jobs - 1].begin(), proposed[jobs - 1].end());
        }
        QVERIFY(!proposed[0].isEmpty());
        QCOMPARE(proposed[1], proposed[0]);
        QCOMPARE(summaries[1].frames, summaries[0].frames);
        QCOMPARE(summaries[1].inferred, summaries[0].inferred);
        QCOMPARE(summaries[1].suggestions, summaries[0].suggestions);
        QCOMPARE(summaries[1].verified, summaries[0].verified);
        QCOMPARE(summaries[1].corrected, summaries[0].corrected);
    }

    // A frame with a model's suggestion stays out of an export (its other labels would teach
    // that the proposed marker is background) and the other frames export as before; once a
    // person accepts the suggestion, the frame exports with it.
    void suggestionsReachAnExportOnlyOnceAccepted()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        QVERIFY(exportTo(store, dir.filePath("before")));
        AssistRequest request;
        request.model = kTinyModel;
        request.frames = AssistFrames::All;
        AssistJob job(&store, request);
        QVERIFY(test::runToEnd(job));
        QVERIFY(job.summary().suggestions > 0);
        QVERIFY(exportTo(store, dir.filePath("after")));
        const QMap<QString, QByteArray> before = labelFiles(dir.filePath("before")),
                                        after = labelFiles(dir.filePath("after"));
        for (auto it = after.cbegin(); it != after.cend(); ++it)
            QCOMPARE(it.value(), before.value(it.key()));
        // An export names a frame's file after its display name: "stills/IMG_0004.jpg" is
        // labels/<split>/stills__IMG_0004.txt.
        QSet<QString> waiting;
        for (const Label &l : modelSuggestions(store)) {
            const QString name = store.frame(l.frameId)->displayName;
            waiting << QString(name.left(name.lastIndexOf(u'.'))).replace(u'/', "__") + ".txt";
        }
        for (auto it = before.cbegin(); it != before.cend(); ++it) {
            const bool isWaiting = waiting.contains(QFileInfo(it.key()).fileName());
            QVERIFY2(after.contains(it.key()) != isWaiting, qPrintable(it.key()));
        }

        const Label suggestion = modelSuggestions(store).first();
        ReviewSession session(&store);
        QVERIFY(session.acceptSuggestions(suggestion.frameId));
        QCOMPARE(store.label(suggestion.id)->status, LabelStatus::Accepted);
        QCOMPARE(store.label(suggestion.id)->source, LabelSource::Model); // where it came from
        QVERIFY(exportTo(store, dir.filePath("accepted")));
        const QMap<QString, QByteArray> accepted = labelFiles(dir.filePath("accepted"));
        QCOMPARE(int(accepted.size()), int(after.size()) + 1);
        const QList<Label> frameLabels = store.labels(suggestion.frameId);
        const int active =
            int(std::count_if(frameLabels.cbegin(), frameLabels.cend(),
                              [](const Label &l) { return l.status != LabelStatus::Rejected; }));
        QCOMPARE(lineCount(accepted), lineCount(after) + active);
    }

    void refusesForeignClassNames()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        const int labelsBefore = int(store.labelsByFrame().size());
        AssistRequest request;
        request.model = QStringLiteral(MARKERLABEL_TEST_DATA "/onnx/tiny_foreign_names.onnx");
        request.frames = AssistFrames::All;
        AssistJob job(&store, request);
        QVERIFY(test::runToEnd(job));
        QVERIFY(job.hasFailed());
        for (const char *part : {"tiny_foreign_names.onnx", "refused", "'person'", "'bicycle'"})
            QVERIFY2(job.errorString().contains(QLatin1String(part)),
                     qPrintable(job.errorString()));
        QCOMPARE(int(store.labelsByFrame().size()), labelsBefore);
        QVERIFY(modelSuggestions(store).isEmpty());
    }

    // Which frames are asked about; frames not yet annotated and excluded ones never.
    void choosesFrames_data()
    {
        QTest::addColumn<AssistFrames>("which");
        QTest::newRow("flagged") << AssistFrames::Flagged;
        QTest::newRow("unlabelled") << AssistFrames::Unlabelled;
        QTest::newRow("all") << AssistFrames::All;
    }
    void choosesFrames()
    {
        QFETCH(AssistFrames, which);
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        // A frame whose every label a person rejected counts as unlabelled.
        ReviewSession session(&store);
        for (const Frame &f : store.frames())
            if (f.labelCount > 0 && f.reviewState == ReviewState::Unreviewed) {
                for (const Label &l : store.labels(f.id))
                    QVERIFY(session.rejectLabel(l.id));
                break;
            }
        const QList<Frame> chosen = AssistJob::framesFor(store, which);
        QVERIFY(!chosen.isEmpty());
        const QHash<qint64, QList<Label>> labels = store.labelsByFrame();
        for (const Frame &f : chosen) {
            QCOMPARE(f.detectState, DetectState::Done);
            QVERIFY(f.reviewState != ReviewState::Excluded);
            QVERIFY(f.reviewState != ReviewState::Negative);
            if (which == AssistFrames::Flagged)
                QVERIFY(f.flags.contains(QLatin1String(flag::NeedsReview)));
            if (which == AssistFrames::Unlabelled)
                for (const Label &l : labels.value(f.id))
                    QVERIFY(l.status != LabelStatus::Auto && l.status != LabelStatus::Accepted);
        }
        if (which == AssistFrames::All) {
            int excluded = 0; // or negative
            for (const Frame &f : store.frames())
                excluded +=
                    f.reviewState == ReviewState::Excluded || f.reviewState == ReviewState::Negative
                        ? 1
                        : 0;
            QCOMPARE(int(chosen.size()), int(store.frames().size()) - excluded);
        }
    }

    void cancels()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(test::makeReviewedProject(dir.path(), dir.filePath("p.mlproj"), store));
        AssistRequest request;
        request.model = kTinyModel;
        request.frames = AssistFrames::All;
        AssistJob job(&store, request);
        connect(&job, &Job::progress, &job, [&job](int done, int) {
            if (done > 0)
                job.cancel();
        });
        QVERIFY(test::runToEnd(job));
        QVERIFY(job.summary().cancelled);
        QVERIFY(job.summary().inferred < job.summary().frames);
        // What was inferred before the cancel is cached.
        AssistJob again(&store, request);
        QVERIFY(test::runToEnd(again));
        QCOMPARE(again.summary().cached, job.summary().inferred);
    }
};

QTEST_GUILESS_MAIN(TestAssistJob)
#include "tst_assistjob.moc"
