// Sweep speed: 6 thresholds over 10k frames of cached predictions (read from the project, then
// matched), as the sweep command does after the first run. Prints the time. Not a test.

#include "evaluation/sweep.h"
#include "project/projectstore.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QRandomGenerator>
#include <QTemporaryDir>

using namespace markerlabel;

int main(int argc, char *argv[])
{
    QCoreApplication app(argc, argv);
    const int frames = 10000;
    QTemporaryDir dir;
    ProjectStore store;
    QString error;
    store.open(dir.filePath(QStringLiteral("p.mlproj")), ProjectStore::OpenMode::CreateIfMissing,
               &error);
    QList<NewFrame> rows;
    for (int i = 0; i < frames; ++i)
        rows.append({dir.filePath(QStringLiteral("f%1.jpg").arg(i)),
                     QStringLiteral("f%1.jpg").arg(i), QString(), -1});
    store.addFrames(rows);
    const QList<qint64> ids = store.frameIds(FrameFilter::All, FrameSort::ImportOrder);
    QRandomGenerator rng(1);
    QList<SweepFrame> sweepFrames;
    QHash<qint64, QList<Detection>> predictions, baseline;
    for (qint64 id : ids) {
        SweepFrame f{id, QString(), double(rng.bounded(300)), {}};
        for (int k = 0; k < 2; ++k) {
            const QRectF box(100 + 300 * k, 100, 120, 120);
            f.truth.append({101 + k, box});
            predictions[id].append({101 + k + (rng.bounded(10) == 0 ? 10 : 0),
                                    box.translated(rng.bounded(20), 0), rng.bounded(1.0)});
            if (rng.bounded(2))
                baseline[id].append({101 + k, box, 1.0});
        }
        predictions[id].append({105, QRectF(900, 400, 50, 50), rng.bounded(0.6)});
        sweepFrames << f;
    }
    const qint64 modelSet = store.predictionSet(QStringLiteral("model"), QStringLiteral("bench"));
    const qint64 baseSet =
        store.predictionSet(QStringLiteral("opencv_default"), QStringLiteral("bench"));
    store.savePredictions(modelSet, predictions);
    store.savePredictions(baseSet, baseline);

    double best = 1e9;
    SweepResult result;
    for (int round = 0; round < 3; ++round) {
        QElapsedTimer timer;
        timer.start();
        const QHash<qint64, QList<Detection>> cached = store.predictions(modelSet);
        const QHash<QString, QHash<qint64, QList<Detection>>> baselines{
            {QStringLiteral("opencv_default"), store.predictions(baseSet)}};
        result = Sweep::run(sweepFrames, cached, baselines, {});
        best = std::min(best, timer.nsecsElapsed() / 1e6);
    }
    std::printf("sweep of %lld thresholds over %d frames (%d markers, cached predictions read from "
                "the project): %.0f ms\n",
                qlonglong(SweepOptions().thresholds.size()), frames, frames * 2, best);
    std::printf("recognition at 0.5: %.3f\n", result.rows[2].counts.recognitionRate());
    return 0;
}
