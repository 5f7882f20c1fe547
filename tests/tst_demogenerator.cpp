#include "demo/demogenerator.h"
#include "testsupport.h"

#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QImageReader>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
QByteArray treeHash(const QString &dir)
{
    QStringList files;
    QDirIterator it(dir, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext())
        files << it.next();
    files.sort();
    QCryptographicHash hash(QCryptographicHash::Sha256);
    for (const QString &f : files) {
        QFile file(f);
        file.open(QIODevice::ReadOnly);
        hash.addData(QDir(dir).relativeFilePath(f).toUtf8());
        hash.addData(file.readAll());
    }
    return hash.result();
}
} // namespace

class TestDemoGenerator : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_frames;

private slots:
    void initTestCase() { m_frames = test::makeDemo(m_dir.filePath("a"), true, 1); }

    void coversWhatTheIssueAsksFor()
    {
        QVERIFY(m_frames.size() >= 60);
        QSet<QString> conditions;
        QSet<int> sequences;
        int markers = 0, negatives = 0, foreign = 0;
        for (const DemoFrame &f : m_frames) {
            conditions.insert(f.condition);
            if (f.sequence)
                sequences.insert(f.sequence);
            if (f.markers.isEmpty())
                ++negatives;
            for (const DemoMarker &m : f.markers) {
                ++markers;
                foreign += m.whitelisted ? 0 : 1;
                for (const QPointF &p : m.corners)
                    QVERIFY(p.x() >= 0 && p.y() >= 0 && p.x() < 1280 && p.y() < 720);
            }
            QImageReader reader(QDir(m_dir.filePath("a")).filePath(f.file));
            QCOMPARE(reader.size(), QSize(1280, 720));
        }
        QVERIFY(conditions.contains("sharp") && conditions.contains("motion") && conditions.contains("defocus"));
        QVERIFY(sequences.size() >= 2);
        QVERIFY(negatives >= 3);
        QVERIFY(foreign >= 1);
        QVERIFY(markers > m_frames.size());
    }

    void groundTruthRoundTrips()
    {
        QString error;
        const QList<DemoFrame> read = DemoGenerator::readGroundTruth(m_dir.filePath("a"), &error);
        QVERIFY2(!read.isEmpty(), qPrintable(error));
        QCOMPARE(read.size(), m_frames.size());
        for (int i = 0; i < read.size(); ++i) {
            QCOMPARE(read[i].file, m_frames[i].file);
            QCOMPARE(read[i].markers.size(), m_frames[i].markers.size());
            for (int m = 0; m < read[i].markers.size(); ++m) {
                QCOMPARE(read[i].markers[m].id, m_frames[i].markers[m].id);
                QVERIFY((read[i].markers[m].corners[2] - m_frames[i].markers[m].corners[2]).manhattanLength() < 1e-3);
            }
        }
    }

    void sequenceBlurPeaksInTheMiddle()
    {
        QList<double> blur;
        for (const DemoFrame &f : m_frames)
            if (f.sequence == 1)
                blur << f.motionLength;
        QVERIFY(blur.size() >= 8);
        const double middle = blur[blur.size() / 2];
        QVERIFY(middle > blur.first() + 10);
        QVERIFY(middle > blur.last() + 10);
    }

    void sameSeedSameBytesOtherSeedOtherBytes()
    {
        test::makeDemo(m_dir.filePath("b"), true, 1);
        QCOMPARE(treeHash(m_dir.filePath("a")), treeHash(m_dir.filePath("b")));
        // Another seed, another set (the small set is enough to see that).
        test::makeDemo(m_dir.filePath("c1"), false, 1);
        test::makeDemo(m_dir.filePath("c2"), false, 2);
        QVERIFY(treeHash(m_dir.filePath("c1")) != treeHash(m_dir.filePath("c2")));
    }

    void unwritableTargetIsAnError()
    {
        QString error;
        QVERIFY(DemoGenerator::generate("/proc/markerlabel-demo", {}, &error).isEmpty());
        QVERIFY(error.contains("/proc/markerlabel-demo"));
    }
};

QTEST_GUILESS_MAIN(TestDemoGenerator)
#include "tst_demogenerator.moc"
