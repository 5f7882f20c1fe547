// Damaged and unexpected bags: the damage named with the bag and where it lies, every frame before
// it kept; a missing topic and one that is no image named; a cancelled import keeps what it
// imported; a bag inside a folder named, not walked.
#include "bagimporterfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestDamagedBags : public QObject, protected BagImporterFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    void namesTheDamageAndKeepsWhatCameBefore_data()
    {
        QTest::addColumn<QString>("source"); // a bag file of ../shared/rosbags
        QTest::addColumn<QString>("damage");
        QTest::addColumn<QString>("messagePart");
        QTest::addColumn<int>("minKept");
        QTest::addColumn<int>("maxKept");
        const QString mcap = "r2_mcap_rgb8_uncompressed/r2_mcap_rgb8_uncompressed_0.mcap";
        const QString zstdMcap = "r2_mcap_bgr8_zstd/r2_mcap_bgr8_zstd_0.mcap";
        QTest::newRow("mcap cut off") << mcap << "cut 0.6"
                                      << "cut off at byte" << 1 << 7;
        QTest::newRow("mcap cut after its data") << mcap << "cut data end"
                                                 << "without a footer" << 8 << 8;
        QTest::newRow("ros 1 cut off") << "r1_rgb8_jpeg_uncompressed.bag"
                                       << "cut 0.5"
                                       << "cut off at byte" << 1 << 11;
        QTest::newRow("mcap chunk damaged") << zstdMcap << "flip chunk"
                                            << "chunk at byte" << 0 << 5;
        QTest::newRow("mcap chunk crc wrong") << mcap << "crc"
                                              << "CRC" << 0 << 7;
        QTest::newRow("mcap unknown compression") << zstdMcap << "compression"
                                                  << "compression 'brot'" << 0 << 5;
        QTest::newRow("encoding not supported") << mcap << "encoding"
                                                << "'rgb9' is not supported" << 0 << 0;
        QTest::newRow("definition differs") << mcap << "definition"
                                            << "message definition" << 0 << 0;
        QTest::newRow("ros 1 bz2 chunk damaged") << "r1_mono8_bayer_bz2.bag"
                                                 << "flip ros1"
                                                 << "damaged" << 0 << 11;
        QTest::newRow("db3 damaged") << "r2_jpeg_single.db3"
                                     << "cut 0.5"
                                     << "" << 0 << 5;
        QTest::newRow("not a bag") << "r2_jpeg_single.db3"
                                   << "text"
                                   << "" << 0 << 0;
    }
    void namesTheDamageAndKeepsWhatCameBefore()
    {
        QFETCH(QString, source);
        QFETCH(QString, damage);
        QFETCH(QString, messagePart);
        QFETCH(int, minKept);
        QFETCH(int, maxKept);
        QByteArray bytes = readAll(test::rosbagsDir() + u'/' + source);
        QVERIFY(!bytes.isEmpty());
        if (damage == "cut data end") {
            bytes.truncate(summaryStart(bytes) - 13); // 13: the DataEnd record
        } else if (damage.startsWith("cut ")) {
            bytes.truncate(qsizetype(double(bytes.size()) * damage.mid(4).toDouble()));
        } else if (damage == "flip chunk") { // inside the last chunk's compressed records
            const qsizetype at = chunkOffsets(bytes).constLast() + 9 + 200;
            for (qsizetype i = at; i < at + 16; ++i)
                bytes[i] = char(bytes[i] ^ 0x5A);
        } else if (damage == "flip ros1") {
            for (qsizetype i = bytes.size() / 3; i < bytes.size() / 3 + 64; ++i)
                bytes[i] = char(bytes[i] ^ 0x33);
        } else if (damage == "crc") { // one bit of the last chunk's (uncompressed) records
            const qsizetype at = chunkOffsets(bytes).constLast() + 9 + 400;
            bytes[at] = char(bytes[at] ^ 0x01);
        } else if (damage == "compression") {
            bytes.replace(QByteArray("\x04\0\0\0zstd", 8), QByteArray("\x04\0\0\0brot", 8));
        } else if (damage == "encoding") {
            clearChunkCrcs(bytes);
            bytes.replace(QByteArray("\x05\0\0\0rgb8\0", 9), QByteArray("\x05\0\0\0rgb9\0", 9));
        } else if (damage == "definition") {
            clearChunkCrcs(bytes);
            bytes.replace("uint32 step", "uint32 stop");
        } else if (damage == "text") {
            bytes = "this is not a bag\n";
        }
        const QString damaged = m_dir.filePath(
            QStringLiteral("damaged%1.%2").arg(++m_project).arg(QFileInfo(source).suffix()));
        test::writeBytes(damaged, bytes);
        const QString good = bagPath("r2_mono8_lz4");
        const ImportResult result = importOnly({damaged, good});
        QVERIFY(!result.problems.isEmpty());
        QCOMPARE(result.problems.first().file, QFileInfo(damaged).absoluteFilePath());
        QVERIFY2(result.problems.first().message.contains(messagePart),
                 qPrintable(result.problems.first().message));
        int kept = 0;
        for (const NewFrame &f : result.frames)
            kept += f.bag->bagPath == QFileInfo(damaged).absoluteFilePath() ? 1 : 0;
        QVERIFY2(kept >= minKept && kept <= maxKept, qPrintable(QString::number(kept)));
        const int ofGood =
            int(std::count_if(result.frames.cbegin(), result.frames.cend(), [&](const NewFrame &f) {
                return f.bag->bagPath == QFileInfo(good).absoluteFilePath();
            }));
        QCOMPARE(ofGood, 8);                    // the good bag after it: all of its frames
        for (const NewFrame &f : result.frames) // what was kept is whole
            QVERIFY(!cv::imread(f.absolutePath.toStdString()).empty());
    }

    void namesAMissingTopicAndATopicThatIsNoImage()
    {
        ImportOptions options;
        options.bagTopics = {"/nope", "/chatter", "/camera/left/image_raw"};
        const ImportResult result = importOnly({bagPath("r2_mcap_multitopic_zstd")}, options);
        QCOMPARE(result.frames.size(), 6);
        QString all;
        for (const ImportProblem &p : result.problems)
            all += p.message + '\n';
        QVERIFY2(all.contains("has no topic /nope") &&
                     all.contains("/camera/right/image_raw/compressed"),
                 qPrintable(all));
        QVERIFY2(all.contains("topic /chatter is std_msgs/msg/String"), qPrintable(all));
    }

    // Cancel (the window's button, Ctrl+C in the CLI) while a bag is read: the job ends, what
    // was imported is in the project and whole, and a second run completes the rest.
    void cancelKeepsWhatWasImported()
    {
        ProjectStore store;
        QVERIFY(store.open(newProjectPath(), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const QString bag = bagPath("r2_mcap_rgb8_uncompressed");
        {
            ImportJob job(&store, {bag});
            int reports = 0;
            connect(&job, &Job::progress, &job, [&] {
                if (++reports == 1)
                    job.cancel();
            });
            QVERIFY(test::runToEnd(job));
            QVERIFY(job.isCancelled());
            QVERIFY(reports >= 1);
        }
        const int kept = store.frameCount();
        QVERIFY2(kept < 8, qPrintable(QString::number(kept)));
        for (const Frame &f : store.frames())
            QVERIFY(!cv::imread(store.absolutePath(f.path).toStdString()).empty());
        const ImportOutcome rest = importInto(store, {bag});
        QCOMPARE(rest.added, 8 - kept);
        QCOMPARE(store.frameCount(), 8);
    }

    void aBagInsideAFolderIsNamedNotWalked()
    {
        const QString folder = m_dir.filePath("with_bag");
        QVERIFY(QDir().mkpath(folder));
        QVERIFY(QFile::copy(bagPath("r2_mono8_lz4"), folder + "/run.mcap"));
        const ImportResult result = importOnly({folder});
        QCOMPARE(result.frames.size(), 0);
        QCOMPARE(result.problems.size(), 1);
        QVERIFY(result.problems.first().message.contains("pass it on its own"));
    }
};

QTEST_GUILESS_MAIN(TestDamagedBags)
#include "tst_damagedbags.moc"
