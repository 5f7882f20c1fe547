#include "export/datasetvalidator.h"
#include "testsupport.h"

#include <QDir>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestDatasetValidator : public QObject
{
    Q_OBJECT
private:
    // A minimal valid detect dataset; `labelText` is the train label file's content.
    QString makeDataset(QTemporaryDir &dir, const QByteArray &labelText,
                        const QByteArray &yaml = {},
                        const cv::Mat &image = cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(90)))
    {
        for (const char *sub : {"images/train", "images/val", "labels/train", "labels/val"})
            QDir().mkpath(dir.filePath(sub));
        test::writeBytes(dir.filePath("images/train/a.png"), test::encode(image, ".png"));
        test::writeBytes(dir.filePath("images/val/b.png"),
                         test::encode(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(9)), ".png"));
        test::writeBytes(dir.filePath("labels/train/a.txt"), labelText);
        test::writeBytes(dir.filePath("labels/val/b.txt"), "0 0.5 0.5 0.2 0.2\n");
        test::writeBytes(
            dir.filePath("data.yaml"),
            yaml.isEmpty()
                ? QByteArray(
                      "path: .\ntrain: images/train\nval: images/val\nnames:\n  0: a\n  1: b\n")
                : yaml);
        return dir.path();
    }

private slots:
    void validDatasetPasses()
    {
        QTemporaryDir dir;
        QCOMPARE(
            DatasetValidator::validate(makeDataset(dir, "1 0.5 0.5 0.2 0.2\n0 0.1 0.1 0.1 0.1\n"),
                                       YoloFormat::Detect),
            QStringList());
    }

    void problemsAreNamed_data()
    {
        QTest::addColumn<QByteArray>("label");
        QTest::addColumn<QByteArray>("yaml");
        QTest::addColumn<bool>("tinyImage");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("column count")
            << QByteArray("1 0.5 0.5 0.2\n") << QByteArray() << false << "4 columns";
        QTest::newRow("class >= nc")
            << QByteArray("2 0.5 0.5 0.2 0.2\n") << QByteArray() << false << "class 2 but nc is 2";
        QTest::newRow("out of range")
            << QByteArray("0 0.5 1.2 0.2 0.2\n") << QByteArray() << false << "outside";
        QTest::newRow("duplicate") << QByteArray("0 0.5 0.5 0.2 0.2\n0 0.5 0.5 0.2 0.2\n")
                                   << QByteArray() << false << "line 2: duplicate row";
        QTest::newRow("no val") << QByteArray("0 0.5 0.5 0.2 0.2\n")
                                << QByteArray("train: images/train\nnames: [a, b]\n") << false
                                << "no 'val'";
        QTest::newRow("empty split")
            << QByteArray("0 0.5 0.5 0.2 0.2\n")
            << QByteArray("train: images/train\nval: images/none\nnames: [a, b]\n") << false
            << "has no images";
        QTest::newRow("tiny image")
            << QByteArray("0 0.5 0.5 0.2 0.2\n") << QByteArray() << true << "not over 9 px";
        QTest::newRow("bad yaml") << QByteArray("0 0.5 0.5 0.2 0.2\n")
                                  << QByteArray("train: x\nnc: 5\nnames: [a]\n") << false
                                  << "data.yaml";
    }
    void problemsAreNamed()
    {
        QFETCH(QByteArray, label);
        QFETCH(QByteArray, yaml);
        QFETCH(bool, tinyImage);
        QFETCH(QString, messagePart);
        QTemporaryDir dir;
        const QString root = makeDataset(dir, label, yaml,
                                         tinyImage ? cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(1))
                                                   : cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(90)));
        const QStringList problems = DatasetValidator::validate(root, YoloFormat::Detect);
        QVERIFY(!problems.isEmpty());
        QVERIFY2(problems.join('\n').contains(messagePart), qPrintable(problems.join('\n')));
    }
};

QTEST_GUILESS_MAIN(TestDatasetValidator)
#include "tst_datasetvalidator.moc"
