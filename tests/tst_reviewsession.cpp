#include "review/reviewsession.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
Label autoLabel(int markerId, double x)
{
    Label l;
    l.markerId = markerId;
    l.classIndex = MarkerSet::preset("rcll")->classFor(markerId)->classIndex;
    l.corners = {QPointF(x, 10), QPointF(x + 40, 10), QPointF(x + 40, 50), QPointF(x, 50)};
    l.box = boundingBox(l.corners);
    l.pass = "default";
    return l;
}
} // namespace

class TestReviewSession : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    int m_projects = 0;
    std::unique_ptr<ProjectStore> m_store;
    QList<qint64> m_frames;

    // A fresh project: frame 0 with labels 101 (auto) and 102 (suggested), frame 1 with 103 (auto),
    // frame 2 without labels.
    void makeProject()
    {
        m_store = std::make_unique<ProjectStore>();
        QVERIFY(m_store->open(m_dir.filePath(QStringLiteral("p%1.mlproj").arg(m_projects++)),
                              ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QVERIFY(m_store->setMarkerSet(*MarkerSet::preset("rcll")));
        m_store->addFrames({{m_dir.filePath("a.jpg"), "a.jpg", "", -1},
                            {m_dir.filePath("b.jpg"), "b.jpg", "", -1},
                            {m_dir.filePath("c.jpg"), "c.jpg", "", -1}});
        m_frames.clear();
        for (const Frame &f : m_store->frames())
            m_frames << f.id;
        FrameDetection a;
        a.frameId = m_frames[0];
        a.ok = true;
        a.width = 640;
        a.height = 480;
        a.labels = {autoLabel(101, 10)};
        a.flags = {"needs_review", "low_sharpness"};
        FrameDetection b;
        b.frameId = m_frames[1];
        b.ok = true;
        b.width = 640;
        b.height = 480;
        b.labels = {autoLabel(103, 100)};
        FrameDetection c;
        c.frameId = m_frames[2];
        c.ok = true;
        c.width = 640;
        c.height = 480;
        QVERIFY(m_store->saveDetections({a, b, c}));
        Label suggestion = autoLabel(102, 200);
        suggestion.frameId = m_frames[0];
        suggestion.source = LabelSource::Propagated;
        suggestion.status = LabelStatus::Suggested;
        QVERIFY(m_store->insertLabel(suggestion) > 0);
    }
    Label labelWith(qint64 frameId, int markerId)
    {
        for (const Label &l : m_store->labels(frameId))
            if (l.markerId == markerId)
                return l;
        return {};
    }

private slots:
    void init() { makeProject(); }

    void acceptFrameAcceptsAutoLabelsOnly()
    {
        ReviewSession session(m_store.get());
        QSignalSpy changed(&session, &ReviewSession::frameChanged);
        QVERIFY(session.acceptFrame(m_frames[0]));
        QCOMPARE(m_store->frame(m_frames[0])->reviewState, ReviewState::Reviewed);
        QCOMPARE(labelWith(m_frames[0], 101).status, LabelStatus::Accepted);
        QCOMPARE(labelWith(m_frames[0], 102).status, LabelStatus::Suggested);
        QVERIFY(!changed.isEmpty());
        QCOMPARE(session.undoStack()->count(), 1); // one step for the whole frame
        session.undoStack()->undo();
        QCOMPARE(m_store->frame(m_frames[0])->reviewState, ReviewState::Unreviewed);
        QCOMPARE(labelWith(m_frames[0], 101).status, LabelStatus::Auto);
        session.undoStack()->redo();
        QCOMPARE(labelWith(m_frames[0], 101).status, LabelStatus::Accepted);
    }

    void edits_data()
    {
        QTest::addColumn<QString>("edit");
        QTest::newRow("set id") << "set id";
        QTest::newRow("reject") << "reject";
        QTest::newRow("delete") << "delete";
        QTest::newRow("accept suggestions") << "accept suggestions";
        QTest::newRow("negative") << "negative";
        QTest::newRow("excluded") << "excluded";
        QTest::newRow("draw") << "draw";
    }
    // Each edit reaches the store at once; undo restores exactly the stored state; redo again.
    void edits()
    {
        QFETCH(QString, edit);
        ReviewSession session(m_store.get());
        auto snapshot = [&] {
            QStringList rows;
            for (qint64 f : m_frames) {
                rows << keyword(m_store->frame(f)->reviewState);
                for (const Label &l : m_store->labels(f))
                    rows << QStringLiteral("%1 %2 %3 %4 %5 %6")
                                .arg(l.id)
                                .arg(l.markerId)
                                .arg(l.classIndex)
                                .arg(keyword(l.status), keyword(l.source))
                                .arg(l.corners[2].x());
            }
            return rows;
        };
        const QStringList before = snapshot();
        const Label target = labelWith(m_frames[0], 101);
        bool ok = false;
        if (edit == "set id")
            ok = session.setLabelMarker(target.id, 142);
        else if (edit == "reject")
            ok = session.rejectLabel(target.id);
        else if (edit == "delete")
            ok = session.deleteLabel(target.id);
        else if (edit == "accept suggestions")
            ok = session.acceptSuggestions(m_frames[0]);
        else if (edit == "negative")
            ok = session.setFrameState(m_frames[2], ReviewState::Negative);
        else if (edit == "excluded")
            ok = session.setFrameState(m_frames[1], ReviewState::Excluded);
        else if (edit == "draw")
            ok = session.addManualLabel(m_frames[1], target.corners, 231) > 0;
        QVERIFY(ok);
        const QStringList after = snapshot();
        QVERIFY(after != before);

        if (edit == "set id") {
            const Label changed = *m_store->label(target.id);
            QCOMPARE(changed.markerId, 142);
            QCOMPARE(changed.classIndex, MarkerSet::preset("rcll")->classFor(142)->classIndex);
            QCOMPARE(changed.status, LabelStatus::Accepted);
            // The person's label now, and the original read is kept.
            QCOMPARE(changed.source, LabelSource::Manual);
            QVERIFY2(
                changed.pass.startsWith(QStringLiteral("corrected from %1 (").arg(target.markerId)),
                qPrintable(changed.pass));
        } else if (edit == "reject") {
            QCOMPARE(m_store->label(target.id)->status, LabelStatus::Rejected);
        } else if (edit == "delete") {
            QVERIFY(!m_store->label(target.id));
        } else if (edit == "accept suggestions") {
            QCOMPARE(labelWith(m_frames[0], 102).status, LabelStatus::Accepted);
        } else if (edit == "draw") {
            const Label drawn = labelWith(m_frames[1], 231);
            QCOMPARE(drawn.source, LabelSource::Manual);
            QCOMPARE(drawn.status, LabelStatus::Accepted);
        }
        session.undoStack()->undo();
        QCOMPARE(snapshot(), before);
        session.undoStack()->redo();
        QCOMPARE(snapshot(), after); // the same rows, ids included
    }

    void idOutsideWhitelistIsRefused()
    {
        ReviewSession session(m_store.get());
        QSignalSpy failed(&session, &ReviewSession::editFailed);
        QVERIFY(!session.setLabelMarker(labelWith(m_frames[0], 101).id, 999));
        QCOMPARE(failed.size(), 1);
        QVERIFY(failed[0][0].toString().contains("999"));
        QCOMPARE(session.addManualLabel(m_frames[0], {}, 5), 0);
        QCOMPARE(session.undoStack()->count(), 0);
        QCOMPARE(labelWith(m_frames[0], 101).markerId, 101);
    }

    void dragStepsMergeIntoOneUndo()
    {
        ReviewSession session(m_store.get());
        const Label l = labelWith(m_frames[0], 101);
        Corners c = l.corners;
        for (int i = 1; i <= 5; ++i) {
            for (QPointF &p : c)
                p += QPointF(2, 1);
            QVERIFY(session.moveLabel(l.id, c));
        }
        QCOMPARE(session.undoStack()->count(), 1);
        QCOMPARE(m_store->label(l.id)->corners[0], l.corners[0] + QPointF(10, 5));
        QCOMPARE(m_store->label(l.id)->box.topLeft(), l.corners[0] + QPointF(10, 5));
        session.undoStack()->undo();
        QCOMPARE(m_store->label(l.id)->corners[0], l.corners[0]);
    }

    // Never a negative with labels: refused while a label is not rejected, allowed once all are.
    void negativeNeedsAFrameWithoutLabels()
    {
        ReviewSession session(m_store.get());
        QSignalSpy failed(&session, &ReviewSession::editFailed);
        QVERIFY(!session.setFrameState(m_frames[1], ReviewState::Negative));
        QCOMPARE(failed.size(), 1);
        QVERIFY(failed.first().first().toString().contains("b.jpg"));
        QCOMPARE(m_store->frame(m_frames[1])->reviewState, ReviewState::Unreviewed);
        QVERIFY(session.rejectLabel(labelWith(m_frames[1], 103).id));
        QVERIFY(session.setFrameState(m_frames[1], ReviewState::Negative));
        QCOMPARE(m_store->frame(m_frames[1])->reviewState, ReviewState::Negative);
    }

    void undoWalksBackAcrossFrames()
    {
        ReviewSession session(m_store.get());
        QSignalSpy changed(&session, &ReviewSession::frameChanged);
        QVERIFY(session.acceptFrame(m_frames[0]));
        QVERIFY(session.setFrameState(m_frames[2], ReviewState::Negative));
        changed.clear();
        session.undoStack()->undo();
        QCOMPARE(changed.last()[0].toLongLong(), m_frames[2]);
        session.undoStack()->undo();
        QCOMPARE(changed.last()[0].toLongLong(), m_frames[0]);
        QCOMPARE(m_store->frame(m_frames[0])->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_store->frame(m_frames[1])->reviewState, ReviewState::Unreviewed);
    }

    void editsSurviveReopening()
    {
        const QString file = m_store->filePath();
        {
            ReviewSession session(m_store.get());
            QVERIFY(session.setLabelMarker(labelWith(m_frames[0], 101).id, 111));
        }
        m_store.reset(); // no save step anywhere
        ProjectStore again;
        QVERIFY(again.open(file, ProjectStore::OpenMode::OpenExisting, nullptr));
        bool found = false;
        for (const Label &l : again.labels(m_frames[0]))
            found |= l.markerId == 111;
        QVERIFY(found);
    }
};

QTEST_GUILESS_MAIN(TestReviewSession)
#include "tst_reviewsession.moc"
