#include "export/datasetexporter.h"
#include "export/yoloimporter.h"
#include "exportfixture.h"

#include <QCryptographicHash>
#include <QDirIterator>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
QMap<QString, QByteArray> contents(const QString &dir)
{
    QMap<QString, QByteArray> files;
    QDirIterator it(dir, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString path = it.next();
        const QString relative = QDir(dir).relativeFilePath(path);
        if (relative == QLatin1String(DatasetExporter::kManifest))
            continue;
        QFile f(path);
        f.open(QIODevice::ReadOnly);
        QByteArray bytes = f.readAll();
        if (relative == QLatin1String("data.yaml")) { // drop the lines naming where it was written
            QList<QByteArray> kept;
            for (const QByteArray &line : bytes.split('\n'))
                if (!line.startsWith('#') && !line.startsWith("path:"))
                    kept << line;
            bytes = kept.join('\n');
        }
        files.insert(relative, bytes);
    }
    return files;
}
} // namespace

class TestYoloImporter : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;

private slots:
    void initTestCase()
    {
        QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store));
    }

    void roundTripGivesTheSameFiles_data()
    {
        QTest::addColumn<int>("format");
        QTest::newRow("detect") << int(YoloFormat::Detect);
        QTest::newRow("obb") << int(YoloFormat::Obb);
        QTest::newRow("pose") << int(YoloFormat::Pose);
    }
    void roundTripGivesTheSameFiles()
    {
        QFETCH(int, format);
        const QString tag = QString::number(format);
        ExportOptions options;
        options.format = YoloFormat(format);
        options.negatives = 1.0;
        options.outDir = m_dir.filePath("a" + tag);
        QString error;
        QVERIFY2(DatasetExporter::exportProject(&m_store, options, nullptr, nullptr, &error),
                 qPrintable(error));

        ProjectStore imported;
        QVERIFY(imported.open(m_dir.filePath("imported" + tag + ".mlproj"),
                              ProjectStore::OpenMode::CreateIfMissing, nullptr));
        YoloImportSummary summary;
        QVERIFY2(YoloImporter::import(&imported, options.outDir, &summary, &error),
                 qPrintable(error));
        QVERIFY(summary.problems.isEmpty());
        QVERIFY(summary.frames > 0);
        QVERIFY(summary.backgrounds > 0);
        for (const Frame &f : imported.frames()) {
            QVERIFY(!f.split.isEmpty());
            QVERIFY(f.reviewState == ReviewState::Reviewed ||
                    f.reviewState == ReviewState::Negative);
        }

        ExportOptions again = options;
        again.outDir = m_dir.filePath("b" + tag);
        QVERIFY2(DatasetExporter::exportProject(&imported, again, nullptr, nullptr, &error),
                 qPrintable(error));
        const QMap<QString, QByteArray> a = contents(options.outDir), b = contents(again.outDir);
        QCOMPARE(b.keys(), a.keys());
        for (auto it = a.cbegin(); it != a.cend(); ++it)
            QVERIFY2(b.value(it.key()) == it.value(), qPrintable(it.key()));

        // Importing the same dataset twice adds nothing.
        YoloImportSummary twice;
        QVERIFY(YoloImporter::import(&imported, options.outDir, &twice, &error));
        QCOMPARE(twice.frames, 0);
        QCOMPARE(twice.alreadyInProject, summary.frames);
    }

    void classesTxtAndIntegerNames()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("images/train"));
        QDir().mkpath(dir.filePath("labels/train"));
        test::writeBytes(dir.filePath("classes.txt"), "101\nM-SS-I\n");
        test::writeBytes(dir.filePath("images/train/x.png"),
                         test::encode(cv::Mat(100, 200, CV_8UC3, cv::Scalar::all(5)), ".png"));
        test::writeBytes(dir.filePath("labels/train/x.txt"),
                         "0 0.5 0.5 0.1 0.2\n1 0.25 0.25 0.1 0.1\n");
        test::writeBytes(dir.filePath("images/train/y.png"),
                         test::encode(cv::Mat(100, 200, CV_8UC3, cv::Scalar::all(6)), ".png"));
        test::writeBytes(dir.filePath("labels/train/y.txt"), "0 0.5 0.5 0.1\n"); // a broken line
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        YoloImportSummary summary;
        QString error;
        QVERIFY2(YoloImporter::import(&store, dir.path(), &summary, &error), qPrintable(error));
        QCOMPARE(summary.frames, 1);
        QCOMPARE(summary.problems.size(), 1);
        QVERIFY(summary.problems[0].contains("y.txt line 1"));
        const QList<Label> labels = store.labels(store.frames().first().id);
        QCOMPARE(labels.size(), 2);
        QCOMPARE(labels[0].markerId, 101);
        QCOMPARE(labels[1].markerId, 242);
        QVERIFY(QLineF(labels[0].box.center(), QPointF(100, 50)).length() < 0.01);
        QCOMPARE(labels[0].status, LabelStatus::Accepted);
        QCOMPARE(store.frames().first().split, QStringLiteral("train"));
    }

    void unknownClassNameImportsNothing()
    {
        QTemporaryDir dir;
        QDir().mkpath(dir.filePath("images/train"));
        test::writeBytes(dir.filePath("data.yaml"),
                         "train: images/train\nval: images/train\nnames:\n  0: person\n");
        test::writeBytes(dir.filePath("images/train/x.png"),
                         test::encode(cv::Mat(20, 20, CV_8UC3, cv::Scalar::all(5)), ".png"));
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QString error;
        QVERIFY(!YoloImporter::import(&store, dir.path(), nullptr, &error));
        QVERIFY2(error.contains("'person'"), qPrintable(error));
        QCOMPARE(store.frameCount(), 0);
    }
};

QTEST_GUILESS_MAIN(TestYoloImporter)
#include "tst_yoloimporter.moc"
