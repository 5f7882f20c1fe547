// Review speed on a large project: open a 100k-frame, 200k-label project to first paint, switch
// frames with the keyboard (neighbours prefetched), switch filters; peak memory. Run offscreen:
//   QT_QPA_PLATFORM=offscreen bench_review [--frames N]
// Not a test: it prints figures, it does not pass or fail.

#include "canvas/framecanvas.h"
#include "demo/demogenerator.h"
#include "mainwindow.h"
#include "project/projectstore.h"
#include "review/framelistmodel.h"

#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QListView>
#include <QTemporaryDir>
#include <QTest>

#include <sys/resource.h>

using namespace markerlabel;

namespace {
double peakRssMb()
{
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;
}

// Frames are symbolic links to the demo's files, so 100k frames need 76 images on disk.
void buildProject(const QString &file, const QString &demoDir, const QList<DemoFrame> &demo,
                  int frames)
{
    ProjectStore store;
    QString error;
    if (!store.open(file, ProjectStore::OpenMode::CreateIfMissing, &error))
        qFatal("%s", qPrintable(error));
    store.setMarkerSet(*MarkerSet::preset(QStringLiteral("rcll")));
    QList<NewFrame> rows;
    for (int i = 0; i < frames; ++i) {
        const DemoFrame &d = demo[i % demo.size()];
        const QString linkDir =
            QStringLiteral("%1/links/%2").arg(QFileInfo(file).absolutePath()).arg(i / 1000);
        if (i % 1000 == 0)
            QDir().mkpath(linkDir);
        const QString path = QStringLiteral("%1/%2.jpg").arg(linkDir).arg(i);
        QFile::link(QDir(demoDir).filePath(d.file), path);
        rows.append({path, QStringLiteral("%1/%2").arg(i / 1000).arg(d.file), QString(), -1});
    }
    if (store.addFrames(rows) != frames)
        qFatal("could not add %d frames: %s", frames, qPrintable(store.lastError()));
    QList<FrameDetection> batch;
    const QList<qint64> ids = store.frameIds(FrameFilter::All, FrameSort::ImportOrder);
    for (int i = 0; i < ids.size(); ++i) {
        FrameDetection d;
        d.frameId = ids[i];
        d.ok = true;
        d.width = 1280;
        d.height = 720;
        d.sharpness = (i * 7919) % 500;
        if (i % 3 == 0)
            d.flags = {QStringLiteral("needs_review"), QStringLiteral("low_sharpness")};
        for (int k = 0; k < 2; ++k) {
            Label l;
            l.markerId = 101 + k;
            l.classIndex = k;
            l.corners = {QPointF(100 + 300 * k, 100), QPointF(250 + 300 * k, 100),
                         QPointF(250 + 300 * k, 250), QPointF(100 + 300 * k, 250)};
            l.pass = QStringLiteral("default");
            d.labels.append(l);
        }
        batch.append(d);
        if (batch.size() == 5000) {
            store.saveDetections(batch);
            batch.clear();
        }
    }
    store.saveDetections(batch);
}
} // namespace

int main(int argc, char *argv[])
{
    QApplication app(argc, argv);
    int frames = 100000;
    const QStringList args = app.arguments();
    for (int i = 1; i + 1 < args.size(); ++i)
        if (args[i] == QLatin1String("--frames"))
            frames = args[i + 1].toInt();
    QTemporaryDir dir;
    QString error;
    const QString demoDir = dir.filePath(QStringLiteral("demo"));
    const QList<DemoFrame> demo = DemoGenerator::generate(demoDir, {}, &error);
    const QString project = dir.filePath(QStringLiteral("big.mlproj"));
    QElapsedTimer timer;
    timer.start();
    buildProject(project, demoDir, demo, frames);
    std::printf("built %d frames / %d labels in %.1f s\n", frames, frames * 2,
                timer.elapsed() / 1000.0);
    const double rssBefore = peakRssMb();

    MainWindow window;
    window.resize(1280, 800);
    window.show();
    if (!QTest::qWaitForWindowExposed(&window))
        std::fprintf(stderr, "window was not exposed\n");
    timer.restart();
    window.openProject(project);
    window.canvas()->viewport()->repaint(); // first paint of the first frame with its labels
    const double openMs = timer.nsecsElapsed() / 1e6;

    auto *list = window.findChild<QListView *>(QStringLiteral("frameList"));
    list->setFocus();
    QList<double> switches;
    for (int i = 0; i < 60; ++i) {
        QTest::qWait(30); // a glance at the frame; prefetching runs meanwhile
        timer.restart();
        QTest::keyClick(list, Qt::Key_D);
        window.canvas()->viewport()->repaint();
        switches << timer.nsecsElapsed() / 1e6;
    }
    std::sort(switches.begin(), switches.end());
    QList<double> filterSwitches;
    for (int i = 0; i < 3; ++i) {
        for (FrameFilter f : {FrameFilter::NeedsReview, FrameFilter::All, FrameFilter::HardExamples,
                              FrameFilter::All}) {
            timer.restart();
            window.setFilter(f);
            window.canvas()->viewport()->repaint();
            filterSwitches << timer.nsecsElapsed() / 1e6;
        }
    }
    std::sort(filterSwitches.begin(), filterSwitches.end());
    timer.restart();
    window.frameModel()->filterCounts();
    const double countsMs = timer.nsecsElapsed() / 1e6;

    std::printf("open to first paint: %.0f ms\n", openMs);
    std::printf("frame switch (key D to repainted frame with labels): median %.1f ms, 95th %.1f "
                "ms, max %.1f ms\n",
                switches[switches.size() / 2], switches[switches.size() * 95 / 100],
                switches.last());
    std::printf("filter switch: median %.0f ms, max %.0f ms; filter counts: %.0f ms\n",
                filterSwitches[filterSwitches.size() / 2], filterSwitches.last(), countsMs);
    std::printf("peak RSS: %.0f MB (%.0f MB before the window opened the project)\n", peakRssMb(),
                rssBefore);
    return 0;
}
