#include "evaluation/predictionreader.h"
#include "testsupport.h"

#include <QDir>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestPredictionReader : public QObject
{
    Q_OBJECT
private slots:
    void readsUltralyticsOutput()
    {
        QTemporaryDir dir;
        // %g numbers, an appended duplicate, an OBB line, a broken line; b has no file at all.
        test::writeBytes(dir.filePath("a.txt"), "0 0.5 0.5 0.1 0.2 0.91\n1 0.25 0.25 0.1 0.1 0.4\n"
                                                "0 0.5 0.5 0.1 0.2 0.91\n"
                                                "1 0.1 0.1 0.2 0.1 0.2 0.2 0.1 0.2 7e-01\n"
                                                "0 0.5 0.5 0.1\n");
        const QList<PredictionFrame> frames{{1, "stills/a.jpg", QSize(200, 100)},
                                            {2, "b.png", QSize(10, 10)}};
        const PredictionReadResult r =
            PredictionReader::read(dir.path(), frames, {{0, 101}, {1, 102}});
        QVERIFY(r.error.isEmpty());
        QCOMPARE(r.detections.value(1).size(),
                 4); // duplicates are dropped by the matching, not here
        QCOMPARE(r.detections.value(1)[0].markerId, 101);
        QCOMPARE(r.detections.value(1)[0].box, QRectF(90, 40, 20, 20));
        QCOMPARE(r.detections.value(1)[0].confidence, 0.91);
        QCOMPARE(r.detections.value(1)[3].box, QRectF(QPointF(20, 10), QPointF(40, 20)));
        QCOMPARE(r.detections.value(1)[3].confidence, 0.7);
        QVERIFY(r.detections.contains(2));
        QVERIFY(r.detections.value(2).isEmpty());
        QCOMPARE(r.problems.size(), 1);
        QVERIFY2(r.problems[0].contains("a.txt line 5"), qPrintable(r.problems[0]));
    }

    void sharedStemIsAnErrorNamingBoth()
    {
        QTemporaryDir dir;
        const QList<PredictionFrame> frames{{1, "cam1/img.jpg", QSize(10, 10)},
                                            {2, "cam2/img.png", QSize(10, 10)}};
        const PredictionReadResult r = PredictionReader::read(dir.path(), frames, {{0, 101}});
        QVERIFY(r.error.contains("cam1/img.jpg") && r.error.contains("cam2/img.png"));
    }

    void badLines_data()
    {
        QTest::addColumn<QString>("line");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("no confidence") << "0 0.5 0.5 0.1 0.1"
                                       << "5 columns";
        QTest::newRow("unknown class") << "7 0.5 0.5 0.1 0.1 0.9"
                                       << "class 7";
        QTest::newRow("confidence > 1") << "0 0.5 0.5 0.1 0.1 1.5"
                                        << "confidence";
        QTest::newRow("pixels, not normalised") << "0 50 50 10 10 0.9"
                                                << "normalised";
        QTest::newRow("word") << "0 0.5 abc 0.1 0.1 0.9"
                              << "not a number";
    }
    void badLines()
    {
        QFETCH(QString, line);
        QFETCH(QString, messagePart);
        QString error;
        QVERIFY(!PredictionReader::parseLine(line, QSize(100, 100), {{0, 101}}, &error));
        QVERIFY2(error.contains(messagePart), qPrintable(error));
    }

    void missingFolder()
    {
        const PredictionReadResult r = PredictionReader::read("/nonexistent/preds", {}, {});
        QVERIFY(r.error.contains("/nonexistent/preds"));
    }
};

QTEST_GUILESS_MAIN(TestPredictionReader)
#include "tst_predictionreader.moc"
