// A property of imports, over random histories: whatever spelling a bag or a folder is given under
// (a trailing slash, "./", a link, a copy elsewhere or under another name), however often it is
// imported, and however it is re-recorded under the same name with shuffled and repeated record
// times, the project holds every message's (and every still's) image exactly once: no frame lost,
// none twice. Checked by content, against what was written.
#include "bagwriter.h"
#include "testsupport.h"

#include "files/contenthash.h"
#include "project/projectstore.h"

#include <QDir>
#include <QFile>
#include <QHash>
#include <QRandomGenerator>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

#include <opencv2/core.hpp>

using namespace markerlabel;

namespace {
// A small image no other call gives: noise of its own seed.
QByteArray uniqueImage(quint64 seed)
{
    cv::Mat image(48, 64, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    return test::encode(image, ".png");
}

// What the project must hold: the content hash of every image imported so far.
class Expected
{
public:
    void add(const QSet<QByteArray> &hashes) { m_hashes += hashes; }
    const QSet<QByteArray> &hashes() const { return m_hashes; }

private:
    QSet<QByteArray> m_hashes;
};

QList<QByteArray> storedHashes(const ProjectStore &store)
{
    QList<QByteArray> hashes;
    for (const Frame &f : store.frames()) {
        QString ignored;
        hashes << fileContentHash(store.absolutePath(f.path), &ignored).value_or("gone");
    }
    return hashes;
}
} // namespace

class TestSourceIdentity : public QObject
{
    Q_OBJECT
private:
    // One random history over a bag (a single .mcap file or a rosbag2 folder).
    void runBagHistory(quint64 seed, bool folder)
    {
        QTemporaryDir dir;
        QRandomGenerator random(seed);
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const QString original = dir.filePath(folder ? "rec" : "rec.mcap");
        QHash<QString, QSet<QByteArray>> contentOf; // path (as written) -> its messages' images
        quint64 images = seed * 1000;
        auto record = [&](const QString &path) {
            // 3 to 7 messages at times drawn from 3 values: repeats and disorder.
            QList<test::BagMessage> messages;
            QSet<QByteArray> hashes;
            const int n = 3 + int(random.bounded(5));
            for (int i = 0; i < n; ++i) {
                const qint64 t = 1'700'000'000'000'000'000LL + random.bounded(3) * 50'000'000;
                const QByteArray png = uniqueImage(++images);
                hashes.insert(contentHash(png));
                messages.append({"/cam/compressed", "sensor_msgs/msg/CompressedImage", t,
                                 test::cdrCompressedImage(t, png, "png")});
            }
            const QByteArray mcap = test::mcapFile(
                messages, random.bounded(2) ? test::McapChunks::Zstd : test::McapChunks::None);
            if (folder)
                test::writeRosbag2Folder(path, "rec_0.mcap", mcap);
            else
                test::writeBytes(path, mcap);
            contentOf[path] = hashes;
        };
        record(original);
        Expected expected;
        int copies = 0;
        for (int step = 0; step < 12; ++step) {
            const int op = int(random.bounded(7));
            QString spelling = original, source = original;
            if (op == 0) {
                record(original); // a new recording under the old name
                continue;
            } else if (op == 1) {
                spelling = original + "/";
            } else if (op == 2) {
                spelling = dir.path() + "/./" + QFileInfo(original).fileName();
            } else if (op == 3) {
                spelling = dir.filePath(QStringLiteral("link%1").arg(step) +
                                        (folder ? QString() : QStringLiteral(".mcap")));
                QVERIFY(QFile::link(original, spelling));
            } else if (op == 4) { // a copy, elsewhere and under another name
                spelling = dir.filePath(QStringLiteral("copies/%1/other%2")
                                            .arg(copies)
                                            .arg(folder ? QString() : QStringLiteral(".mcap")));
                QDir().mkpath(QFileInfo(spelling).absolutePath());
                if (folder) {
                    QDir().mkpath(spelling);
                    for (const QString &f : QDir(original).entryList(QDir::Files))
                        QVERIFY(QFile::copy(original + u'/' + f, spelling + u'/' + f));
                } else {
                    QVERIFY(QFile::copy(original, spelling));
                }
                contentOf[spelling] = contentOf.value(original);
                source = spelling;
                ++copies;
            } // op 5, 6: the path as it is
            if (!folder && op == 1)
                spelling = original; // a file takes no slash
            test::addImported(store, {spelling});
            expected.add(contentOf.value(source));
            const QList<QByteArray> stored = storedHashes(store);
            const QSet<QByteArray> distinct(stored.cbegin(), stored.cend());
            QVERIFY2(stored.size() == distinct.size(),
                     qPrintable(QStringLiteral("seed %1 step %2 (%3): a frame twice")
                                    .arg(seed)
                                    .arg(step)
                                    .arg(spelling)));
            QVERIFY2(distinct == expected.hashes(),
                     qPrintable(QStringLiteral("seed %1 step %2 (%3): %4 frames, %5 expected")
                                    .arg(seed)
                                    .arg(step)
                                    .arg(spelling)
                                    .arg(distinct.size())
                                    .arg(expected.hashes().size())));
        }
    }

private slots:
    void aBagUnderAnyHistoryHoldsEachFrameOnce_data()
    {
        QTest::addColumn<quint64>("seed");
        QTest::addColumn<bool>("folder");
        for (quint64 seed = 1; seed <= 8; ++seed) {
            QTest::addRow("mcap file, seed %llu", seed) << seed << false;
            QTest::addRow("rosbag2 folder, seed %llu", seed) << seed << true;
        }
    }
    void aBagUnderAnyHistoryHoldsEachFrameOnce()
    {
        QFETCH(quint64, seed);
        QFETCH(bool, folder);
        runBagHistory(seed, folder);
    }

    // A folder of stills under every spelling, and copies of it: each image once.
    void aFolderUnderEverySpellingHoldsEachImageOnce()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("p.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        QSet<QByteArray> expected;
        QDir().mkpath(dir.filePath("frames"));
        for (int i = 0; i < 5; ++i) {
            const QByteArray png = uniqueImage(900 + quint64(i));
            test::writeBytes(dir.filePath(QStringLiteral("frames/img_%1.png").arg(i)), png);
            expected.insert(contentHash(png));
        }
        QVERIFY(QFile::link(dir.filePath("frames"), dir.filePath("link")));
        QDir().mkpath(dir.filePath("copy"));
        for (const QString &f : QDir(dir.filePath("frames")).entryList(QDir::Files))
            QVERIFY(QFile::copy(dir.filePath("frames/" + f), dir.filePath("copy/" + f)));
        for (const QString &spelling :
             {dir.filePath("frames"), dir.filePath("frames/"), dir.path() + "/./frames",
              dir.filePath("link"), dir.filePath("copy"), dir.filePath("frames/img_2.png")}) {
            test::addImported(store, {spelling});
            const QList<QByteArray> stored = storedHashes(store);
            QCOMPARE(QSet<QByteArray>(stored.cbegin(), stored.cend()), expected);
            QCOMPARE(stored.size(), expected.size());
        }
    }
};

QTEST_GUILESS_MAIN(TestSourceIdentity)
#include "tst_sourceidentity.moc"
