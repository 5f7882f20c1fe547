// Export speed: a 10k-frame dataset without augmentation against copying the same image files,
// in the same run. Prints both times and the ratio. Not a test.
//   bench_export [--frames N]

#include "demo/demogenerator.h"
#include "export/datasetexporter.h"
#include "files/contenthash.h"
#include "files/regularfile.h"
#include "project/projectstore.h"

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>

using namespace markerlabel;

int main(int argc, char *argv[])
{
    QCoreApplication app(argc, argv);
    int frames = 10000;
    const QStringList args = app.arguments();
    for (int i = 1; i + 1 < args.size(); ++i)
        if (args[i] == QLatin1String("--frames"))
            frames = args[i + 1].toInt();
    QTemporaryDir dir;
    QString error;
    const QList<DemoFrame> demo =
        DemoGenerator::generate(dir.filePath(QStringLiteral("demo")), {}, &error);
    // Real, distinct files (copies of the demo frames), as a project would have.
    QStringList sources;
    QDir().mkpath(dir.filePath(QStringLiteral("frames")));
    for (int i = 0; i < frames; ++i) {
        const QString target =
            dir.filePath(QStringLiteral("frames/f%1.jpg").arg(i, 6, 10, QChar(u'0')));
        QFile::copy(QDir(dir.filePath(QStringLiteral("demo"))).filePath(demo[i % demo.size()].file),
                    target);
        sources << target;
    }
    ProjectStore store;
    store.open(dir.filePath(QStringLiteral("p.mlproj")), ProjectStore::OpenMode::CreateIfMissing,
               &error);
    store.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll")));
    // Recorded as the folder they were imported from: an export copies only frames of a source.
    store.addSources({Source{SourceKind::Folder, dir.filePath(QStringLiteral("frames")), {}, {}}});
    QList<NewFrame> rows;
    for (const QString &s : sources)
        rows.append({s, QFileInfo(s).fileName(), QString(), -1});
    store.addFrames(rows);
    QList<FrameDetection> detections;
    const QList<qint64> ids = store.frameIds(FrameFilter::All, FrameSort::ImportOrder);
    for (qint64 id : ids) {
        FrameDetection d;
        d.frameId = id;
        d.ok = true;
        d.width = 1280;
        d.height = 720;
        // Each image's identity as annotate records it, so the export checks the content.
        const QString image = store.absolutePath(store.frame(id)->path);
        QString ignored;
        d.file = statIdentity(image).value_or(FileIdentity{});
        d.file.hash = fileContentHash(image, &ignored).value_or(QByteArray());
        for (int k = 0; k < 2; ++k) {
            Label l;
            l.markerId = 101 + k;
            l.classIndex = k;
            l.status = LabelStatus::Accepted;
            l.corners = {QPointF(100 + 400 * k, 100), QPointF(300 + 400 * k, 100),
                         QPointF(300 + 400 * k, 300), QPointF(100 + 400 * k, 300)};
            d.labels << l;
        }
        detections << d;
    }
    store.saveDetections(detections);
    for (qint64 id : ids)
        store.setReviewState(id, ReviewState::Reviewed);

    double bestCopy = 1e9, bestExport = 1e9;
    for (int round = 0; round < 3; ++round) {
        const QString copyDir = dir.filePath(QStringLiteral("copy%1").arg(round));
        QDir().mkpath(copyDir);
        QElapsedTimer timer;
        timer.start();
        for (const QString &s : sources)
            QFile::copy(s, copyDir + u'/' + QFileInfo(s).fileName());
        bestCopy = std::min(bestCopy, timer.nsecsElapsed() / 1e9);

        ExportOptions options;
        options.outDir = dir.filePath(QStringLiteral("export%1").arg(round));
        options.resplit = true;
        timer.restart();
        if (!DatasetExporter::exportProject(&store, options, nullptr, nullptr, &error))
            qFatal("export failed: %s", qPrintable(error));
        bestExport = std::min(bestExport, timer.nsecsElapsed() / 1e9);
    }
    std::printf("%d frames (1280x720 JPEG, 2 labels each)\n", frames);
    std::printf("copying the image files: %.2f s\n", bestCopy);
    std::printf("export (plan, copy, label files, data.yaml, validation): %.2f s\n", bestExport);
    std::printf("ratio export / copy: %.2f\n", bestExport / bestCopy);
    return 0;
}
