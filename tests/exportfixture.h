#pragma once

// A reviewed demo project for the export tests: the small demo set, auto-annotated, with about
// half the labelled frames accepted, two negatives, one exclusion, one rejected label.

#include "jobs/annotatejob.h"
#include "media/importer.h"
#include "review/reviewsession.h"
#include "testsupport.h"

#include <QDir>
#include <QSignalSpy>

namespace markerlabel::test {

inline bool makeReviewedProject(const QString &dir, const QString &file, ProjectStore &store)
{
    makeDemo(dir + QStringLiteral("/demo"));
    if (!store.open(file, ProjectStore::OpenMode::CreateIfMissing, nullptr))
        return false;
    store.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll")));
    addImported(store, {dir + QStringLiteral("/demo")});
    DetectorConfig config;
    config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
    AnnotateJob job(&store, FrameDetector::create(config, nullptr), store.framesToAnnotate(false),
                    2);
    QSignalSpy finished(&job, &AnnotateJob::finished);
    job.start();
    if (!finished.wait(60000))
        return false;
    ReviewSession session(&store);
    int labelled = 0, negatives = 0;
    bool excluded = false, rejected = false;
    for (const Frame &f : store.frames()) {
        if (f.labelCount > 0 && labelled++ % 2 == 0) {
            if (!rejected && f.labelCount > 1) {
                session.rejectLabel(store.labels(f.id).first().id);
                rejected = true;
            }
            session.acceptFrame(f.id);
        } else if (f.labelCount == 0 && negatives < 2 &&
                   f.displayName.startsWith(QLatin1String("stills/"))) {
            session.setFrameState(f.id, ReviewState::Negative);
            ++negatives;
        } else if (f.labelCount > 0 && !excluded) {
            session.setFrameState(f.id, ReviewState::Excluded);
            excluded = true;
        }
    }
    // One labelled frame left unreviewed in the review queue, as a sequence check flags a frame
    // with fewer markers than its neighbours (the robust passes leave few flagged frames here).
    bool queued = false;
    for (const Frame &f : store.frames())
        if (!queued && f.labelCount > 0 && f.reviewState == ReviewState::Unreviewed &&
            !f.flags.contains(QLatin1String(flag::NeedsReview)))
            queued = store.replaceSuggestions(
                {}, {}, {{f.id, {QString::fromLatin1(flag::FewerThanNeighbours)}}});
    return rejected && excluded && negatives == 2 && queued;
}

// `yolo predict save_txt=True save_conf=True` output that agrees exactly with the accepted labels
// of the test split, at confidence 0.87. Returns the number of markers written.
inline int writePerfectPredictions(const ProjectStore &store, const QString &dir)
{
    QDir().mkpath(dir);
    int markers = 0;
    for (const Frame &f : store.frames()) {
        if (f.split != QLatin1String("test"))
            continue;
        QStringList lines;
        for (const Label &l : store.labels(f.id)) {
            if (l.status != LabelStatus::Accepted)
                continue;
            const QRectF b = boundingBox(l.corners);
            lines << QStringLiteral("%1 %2 %3 %4 %5 0.87")
                         .arg(l.classIndex)
                         .arg(b.center().x() / f.width)
                         .arg(b.center().y() / f.height)
                         .arg(b.width() / f.width)
                         .arg(b.height() / f.height);
            ++markers;
        }
        writeBytes(dir + u'/' + QFileInfo(f.displayName).completeBaseName() +
                       QStringLiteral(".txt"),
                   (lines.join(u'\n') + u'\n').toUtf8());
    }
    return markers;
}

} // namespace markerlabel::test
