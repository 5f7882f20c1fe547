#include "demo/demogenerator.h"
#include "testsupport.h"

#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QImageReader>
#include <QMap>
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
        QVERIFY(conditions.contains("sharp") && conditions.contains("motion") &&
                conditions.contains("defocus"));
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
                QVERIFY((read[i].markers[m].corners[2] - m_frames[i].markers[m].corners[2])
                            .manhattanLength() < 1e-3);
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

    // The camera-like evaluation set: real photographs behind, every kind of frame the
    // evaluation needs (sharp, motion, defocus, negative; cut, occluded and foreign markers),
    // deterministic, and never written over a user's files.
    void cameraSetCoversTheHardCases()
    {
        CameraSetOptions options;
        options.seed = 5;
        options.frames = 40;
        options.sequences = 2;
        options.sequenceLength = 4;
        options.backgrounds = {QDir(test::realDataDir()).filePath("aruco_test_img_01.jpg"),
                               QDir(test::realDataDir()).filePath("chocclusion_original.jpg")};
        QString error;
        const QList<DemoFrame> frames =
            DemoGenerator::generateCameraSet(m_dir.filePath("cam1"), options, &error);
        QVERIFY2(!frames.isEmpty(), qPrintable(error));
        QCOMPARE(frames.size(), 40 + 2 * 4);
        QMap<QString, int> conditions;
        int cut = 0, occluded = 0, foreign = 0;
        for (const DemoFrame &f : frames) {
            ++conditions[f.condition];
            for (const DemoMarker &m : f.markers) {
                cut += m.cut;
                occluded += m.occluded;
                foreign += !m.whitelisted;
                if (m.cut) { // really across the border
                    const QRectF box = boundingBox(m.corners);
                    QVERIFY(box.left() < 0 || box.top() < 0 || box.right() > 1280 ||
                            box.bottom() > 720);
                }
            }
            QCOMPARE(QImageReader(QDir(m_dir.filePath("cam1")).filePath(f.file)).size(),
                     QSize(1280, 720));
        }
        for (const char *c : {"sharp", "motion", "defocus", "negative"})
            QVERIFY2(conditions.value(QLatin1String(c)) > 0, c);
        QVERIFY(cut > 0);
        QVERIFY(occluded > 0);
        QVERIFY(foreign > 0);
        QCOMPARE(DemoGenerator::readGroundTruth(m_dir.filePath("cam1"), &error).size(),
                 frames.size());
        QVERIFY(
            !DemoGenerator::generateCameraSet(m_dir.filePath("cam2"), options, &error).isEmpty());
        QCOMPARE(treeHash(m_dir.filePath("cam1")), treeHash(m_dir.filePath("cam2")));
        // A folder with someone's files is refused; a photo that cannot be read is named.
        QDir().mkpath(m_dir.filePath("theirs"));
        test::writeBytes(m_dir.filePath("theirs/notes.txt"), "mine");
        QVERIFY(
            DemoGenerator::generateCameraSet(m_dir.filePath("theirs"), options, &error).isEmpty());
        QVERIFY(error.contains("not empty"));
        options.backgrounds << m_dir.filePath("theirs/notes.txt");
        QVERIFY(
            DemoGenerator::generateCameraSet(m_dir.filePath("cam3"), options, &error).isEmpty());
        QVERIFY(error.contains("notes.txt"));
    }

    // The same seed gives the same frames whatever compiler built the generator (CI runs the
    // tests built by GCC and by clang; a call's arguments are evaluated in an unspecified order,
    // so no call may draw two of them from the generator). Camera-set seed 12's tenth still as
    // GCC's build rendered it when the README's figures were measured.
    void theCameraSetIsTheSameWhateverTheCompiler()
    {
        CameraSetOptions options;
        options.seed = 12;
        options.frames = 10;
        options.sequences = 0;
        // (opencv-doc, which scripts/install-deps.sh installs, holds the photographs.)
        options.backgrounds = DemoGenerator::backgroundPhotos(
            QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
        QVERIFY(!options.backgrounds.isEmpty());
        QString error;
        const QList<DemoFrame> frames =
            DemoGenerator::generateCameraSet(m_dir.filePath("seed12"), options, &error);
        QVERIFY2(frames.size() == 10, qPrintable(error));
        const DemoFrame &still = frames[9];
        QCOMPARE(still.condition, QStringLiteral("motion"));
        QVERIFY(qAbs(still.motionLength - 18.7289) < 1e-3);
        QVERIFY(qAbs(still.motionAngle - 101.8384) < 1e-3);
        const QList<std::pair<int, QPointF>> expected{
            {121, {167.8132, 357.9925}}, {202, {482.7369, 259.6267}}, {241, {833.0124, 136.4101}}};
        QCOMPARE(still.markers.size(), expected.size());
        for (qsizetype i = 0; i < expected.size(); ++i) {
            QCOMPARE(still.markers[i].id, expected[i].first);
            const QPointF d = still.markers[i].corners[0] - expected[i].second;
            QVERIFY2(qAbs(d.x()) < 1e-3 && qAbs(d.y()) < 1e-3,
                     qPrintable(QStringLiteral("%1: %2, %3")
                                    .arg(expected[i].first)
                                    .arg(still.markers[i].corners[0].x())
                                    .arg(still.markers[i].corners[0].y())));
        }
    }

    // Background photos are found by content and size, and images of markers, boards and
    // text are left out by their names.
    void backgroundPhotosLeaveMarkerImagesOut()
    {
        const QStringList photos = DemoGenerator::backgroundPhotos(test::realDataDir());
        QVERIFY(!photos.isEmpty());
        for (const QString &p : photos)
            QVERIFY2(!p.contains("aruco") && !p.contains("marker"), qPrintable(p));
        QVERIFY(DemoGenerator::backgroundPhotos(m_dir.filePath("nothing-here")).isEmpty());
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
