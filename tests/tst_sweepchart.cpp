#include "charts/sweepchart.h"

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QFile>
#include <QFileDialog>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QListWidget>
#include <QPushButton>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <QValueAxis>

using namespace markerlabel;

namespace {
SweepResult sample()
{
    const QList<SweepFrame> frames{{1, "a.jpg", 20, {{101, QRectF(0, 0, 10, 10)}}},
                                   {2, "b.jpg", 200, {{102, QRectF(0, 0, 10, 10)}}}};
    const QHash<qint64, QList<Detection>> model{{1, {{101, QRectF(0, 0, 10, 10), 0.75}}},
                                                {2, {{102, QRectF(0, 0, 10, 10), 0.45}}}};
    const QHash<QString, QHash<qint64, QList<Detection>>> base{
        {"opencv_default", {{2, {{102, QRectF(0, 0, 10, 10), 1.0}}}}}};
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
        // End points are drawn whole: the axes reach past the first and last threshold and 100 %.
        for (QChartView *view : chart.views()) {
            auto *x = qobject_cast<QValueAxis *>(view->chart()->axes(Qt::Horizontal).value(0));
            auto *y = qobject_cast<QValueAxis *>(view->chart()->axes(Qt::Vertical).value(0));
            QVERIFY(x && y);
            QVERIFY2(x->min() < 0.3 - 0.01 && x->max() > 0.8 + 0.01,
                     qPrintable(QString("%1..%2").arg(x->min()).arg(x->max())));
            QVERIFY(y->min() < 0 && y->max() > 100);
            QVERIFY(!view->chart()->legend()->isVisible()); // one legend for both, below
        }
        // The shared legend names every line in full, wrapped rather than cut in a narrow window.
        QVERIFY2(chart.legendText().contains("YOLO model") &&
                     chart.legendText().contains(
                         "OpenCV, default parameters: recognition 50.0 %, misidentification 0.0 %"),
                 qPrintable(chart.legendText()));
        auto *legend = chart.findChild<QLabel *>("sweepLegend");
        QVERIFY(legend->wordWrap());
        QTRY_VERIFY(legend->width() > 0); // laid out at the first size
        const int wide = legend->width();
        chart.resize(500, 700);
        QTRY_VERIFY(legend->width() < wide); // and again at the narrow one
        QVERIFY(legend->height() >= legend->heightForWidth(legend->width()));
        auto *recognition = qobject_cast<QLineSeries *>(chart.views()[0]->chart()->series()[0]);
        QCOMPARE(recognition->at(0), QPointF(0.3, 100.0));
        QCOMPARE(recognition->at(2), QPointF(0.5, 50.0));
        // Hovering a point shows its rate and the counts behind it.
        emit recognition->hovered(recognition->at(2), true);
        QVERIFY2(chart.hoverText().contains("threshold 0.50") &&
                     chart.hoverText().contains("50.0 %") &&
                     chart.hoverText().contains("correct 1"),
                 qPrintable(chart.hoverText()));
    }

    void exportsAndFrameLists()
    {
        SweepChart chart;
        chart.resize(1000, 700);
        chart.show();
        chart.setResult(sample());
        QTRY_VERIFY(chart.views()[0]->chart()->plotArea().width() > 0); // laid out
        QTemporaryDir dir;
        QString error;
        // Saved through the button and its file dialog, as a person does; the chart says so.
        QPushButton *save = nullptr;
        for (QPushButton *b : chart.findChildren<QPushButton *>())
            if (b->text().startsWith("Save PNG"))
                save = b;
        QVERIFY(save);
        bool answered = false;
        QTimer::singleShot(200, this, [&] {
            auto *dialog = qobject_cast<QFileDialog *>(QApplication::activeModalWidget());
            if (!dialog)
                return;
            auto *name = dialog->findChild<QLineEdit *>("fileNameEdit");
            if (!name)
                return;
            name->setText(dir.filePath("plot"));
            answered = true;
            QMetaObject::invokeMethod(dialog, "accept");
        });
        QTest::mouseClick(save, Qt::LeftButton);
        QVERIFY(answered);
        QVERIFY2(chart.hoverText().startsWith(
                     "Saved plot-recognition.png/.svg and plot-misidentification.png/.svg"),
                 qPrintable(chart.hoverText()));
        const QImage saved(dir.filePath("plot-recognition.png"));
        QCOMPARE(saved.size(), QSize(1000, 680)); // the same picture whatever the window's size
        QVERIFY(chart.saveImages(dir.filePath("small"), &error));
        QVERIFY(!QImage(dir.filePath("small-recognition.png")).isNull());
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
        // The chart lays out its axes and titles in the event loop.
        QTRY_VERIFY(chart.views()[0]->chart()->plotArea().width() > 0);
        if (qEnvironmentVariableIsSet("MARKERLABEL_SCREENSHOT_SWEEP")) {
            chart.grab().save(qEnvironmentVariable("MARKERLABEL_SCREENSHOT_SWEEP"));
            // sweep.png -> sweep-plot.png
            QString plot = qEnvironmentVariable("MARKERLABEL_SCREENSHOT_SWEEP");
            plot.replace(QRegularExpression("\\.png$"), "-plot.png");
            QFile::remove(plot);
            QFile::copy(dir.filePath("plot-recognition.png"), plot);
        }
    }
};

QTEST_MAIN(TestSweepChart)
#include "tst_sweepchart.moc"
