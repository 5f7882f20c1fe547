// The file helpers every reader and writer goes through: only regular files are opened (a FIFO,
// a device, a socket, a folder are refused without blocking, whoever asks), a write is whole or
// not there, and its failures are said in words with the path.
#include "files/contenthash.h"
#include "files/regularfile.h"
#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QScopeGuard>
#include <QTemporaryDir>
#include <QTest>

#include <sys/stat.h>

using namespace markerlabel;

class TestRegularFile : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;

private slots:
    void initTestCase() { QVERIFY(m_dir.isValid()); }

    // Each is refused by all three checks, and at once: a FIFO without a writer would block an
    // open that waited.
    void refusesWhatIsNotARegularFile_data()
    {
        QTest::addColumn<QString>("path");
        QTest::addColumn<QString>("said");
        const QString fifo = m_dir.filePath("pipe.mcap");
        ::mkfifo(QFile::encodeName(fifo).constData(), 0600);
        QTest::newRow("fifo") << fifo << "FIFO";
        QTest::newRow("device") << "/dev/zero"
                                << "device";
        QTest::newRow("folder") << m_dir.path() << "folder";
        QTest::newRow("missing") << m_dir.filePath("nothing.jpg") << "does not exist";
        QFile::link(fifo, m_dir.filePath("link-to-fifo.jpg"));
        QTest::newRow("link to a fifo") << m_dir.filePath("link-to-fifo.jpg") << "FIFO";
    }
    void refusesWhatIsNotARegularFile()
    {
        QFETCH(QString, path);
        QFETCH(QString, said);
        QVERIFY2(notRegularFileReason(path).contains(said), qPrintable(notRegularFileReason(path)));
        QFile file;
        QString error;
        QVERIFY(!openRegularFile(path, file, &error));
        QVERIFY2(error.contains(said), qPrintable(error));
        QVERIFY(!readRegularFile(path, 1 << 20, &error));
        QVERIFY2(error.contains(said), qPrintable(error));
    }

    void readsAFileWithItsIdentity()
    {
        const QString path = m_dir.filePath("a.bin");
        test::writeBytes(path, "some bytes");
        FileIdentity identity;
        QString error;
        const std::optional<QByteArray> bytes = readRegularFile(path, 100, &error, &identity);
        QVERIFY2(bytes, qPrintable(error));
        QCOMPARE(*bytes, QByteArray("some bytes"));
        QCOMPARE(identity.size, 10);
        QCOMPARE(identity.hash, contentHash("some bytes"));
        QCOMPARE(identity.mtimeNs, statIdentity(path)->mtimeNs);
        QCOMPARE(*fileContentHash(path, &error), identity.hash);
        QVERIFY(!readRegularFile(path, 9, &error)); // over the limit: refused, not cut
        QVERIFY2(error.contains("more than"), qPrintable(error));
    }

    void writesWholeOrSaysWhy()
    {
        QString error;
        const QString path = m_dir.filePath("out/deep/frame.png");
        QVERIFY(!writeFileWhole(path, "png", &error)); // its folder must be there
        QVERIFY2(makeFolders(m_dir.filePath("out/deep"), &error), qPrintable(error));
        QVERIFY2(writeFileWhole(path, "png", &error), qPrintable(error));
        QCOMPARE(test::filesUnder(m_dir.filePath("out")), QStringList{"deep/frame.png"});
        const QString longName = m_dir.filePath(QString(252, u'x') + ".png");
        QVERIFY(!writeFileWhole(longName, "png", &error));
        QVERIFY2(error.contains("256 bytes, more than the 255"), qPrintable(error));
        QVERIFY2(error.contains(longName), qPrintable(error));
        QVERIFY(!QFileInfo::exists(longName));
    }

    void saysTheDiskIsFull()
    {
        if (!test::runningAsRoot())
            QSKIP("mounting a small file system needs root");
        const QString small = m_dir.filePath("small");
        QDir().mkpath(small);
        if (QProcess::execute("mount", {"-t", "tmpfs", "-o", "size=1m", "tmpfs", small}) != 0)
            QSKIP("cannot mount a tmpfs here");
        auto unmount = qScopeGuard([&] { QProcess::execute("umount", {"-l", small}); });
        QString error;
        QVERIFY(!writeFileWhole(small + "/big.png", QByteArray(4 << 20, 'x'), &error));
        QVERIFY2(error.contains("the disk is full") && error.contains("big.png"),
                 qPrintable(error));
        QCOMPARE(QDir(small).entryList(QDir::AllEntries | QDir::NoDotAndDotDot | QDir::Hidden),
                 QStringList()); // no half-written temporary left
    }

    void fitsNamesToBytes_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<int>("maxBytes");
        QTest::addColumn<QString>("fitted");
        QTest::newRow("fits") << "camera" << 10 << "camera";
        QTest::newRow("ascii") << "camera" << 3 << "cam";
        QTest::newRow("umlaut not cut") << "üüü" << 5 << "üü"; // 2 bytes each
        QTest::newRow("emoji not cut") << "a😀b" << 4 << "a";   // 4 bytes, a surrogate pair
    }
    void fitsNamesToBytes()
    {
        QFETCH(QString, name);
        QFETCH(int, maxBytes);
        QFETCH(QString, fitted);
        QCOMPARE(fitToBytes(name, maxBytes), fitted);
    }
};

QTEST_GUILESS_MAIN(TestRegularFile)
#include "tst_regularfile.moc"
