#include "charts/sweepchart.h"

#include <QChart>
#include <QChartView>
#include <QFile>
#include <QImage>
#include <QLineSeries>
#include <QListWidget>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
SweepResult sample()
{
    const QList<SweepFrame> frames{{1, "a.jpg", 20, {{101, QRectF(0, 0, 10, 10)}}}, {2, "b.jpg", 200, {{102, QRectF(0, 0, 10, 10)}}}};
    const QHash<qint64, QList<Detection>> model{{1, {{101, QRectF(0, 0, 10, 10), 0.75}}}, {2, {{102, QRectF(0, 0, 10, 10), 0.45}}}};
    const QHash<QString, QHash<qint64, QList<Detection>>> base{{"opencv_default", {{2, {{102, QRectF(0, 0, 10, 10), 1.0}}}}}};
    return Sweep::run(frames, model, base, {});
}
} // namespace

class TestSweepChart : public QObject
{
    Q_OBJECT
private slots:
    void showsCurvesAndBaselines()
    {
        SweepChart chart;
        chart.resize(1000, 700);
        chart.show();
        chart.setResult(sample());
        QCOMPARE(chart.views().size(), 2);
        for (QChartView *view : chart.views()) {
            const QList<QAbstractSeries *> series = view->chart()->series();
            QCOMPARE(series.size(), 2); // the model curve and the OpenCV line
            auto *curve = qobject_cast<QLineSeries *>(series[0]);
            QCOMPARE(curve->count(), 6);
        }
        auto *recognition = qobject_cast<QLineSeries *>(chart.views()[0]->chart()->series()[0]);
        QCOMPARE(recognition->at(0), QPointF(0.3, 100.0));
        QCOMPARE(recognition->at(2), QPointF(0.5, 50.0));
        // Hovering a point shows its rate and the counts behind it.
        emit recognition->hovered(recognition->at(2), true);
        QVERIFY2(chart.hoverText().contains("threshold 0.50") && chart.hoverText().contains("50.0 %")
                     && chart.hoverText().contains("correct 1"),
                 qPrintable(chart.hoverText()));
    }

    void exportsAndFrameLists()
    {
        SweepChart chart;
        chart.resize(1000, 700);
        chart.show();
        chart.setResult(sample());
        QTest::qWait(50);
        QTemporaryDir dir;
        QString error;
        QVERIFY(chart.saveImages(dir.filePath("plot"), &error));
        QVERIFY(!QImage(dir.filePath("plot-recognition.png")).isNull());
        QFile svg(dir.filePath("plot-misidentification.svg"));
        QVERIFY(svg.open(QIODevice::ReadOnly));
        QVERIFY(svg.readAll().contains("<svg"));
        QVERIFY(chart.saveCsv(dir.filePath("s.csv"), &error));
        QFile csv(dir.filePath("s.csv"));
        csv.open(QIODevice::ReadOnly);
        QVERIFY(csv.readLine().startsWith("method,threshold,recognition_rate"));
        // At the recommended threshold the model finds a.jpg, which OpenCV missed.
        auto *better = chart.findChild<QListWidget *>("modelBetter");
        QCOMPARE(better->count(), 1);
        QSignalSpy activated(&chart, &SweepChart::frameActivated);
        emit better->itemActivated(better->item(0));
        QCOMPARE(activated.size(), 1);
        QCOMPARE(activated[0][0].toString(), QStringLiteral("a.jpg"));
        QTest::qWait(50); // the chart lays out its axes and titles in the event loop
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT_SWEEP"))
            chart.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT_SWEEP"));
    }
};

QTEST_MAIN(TestSweepChart)
#include "tst_sweepchart.moc"
