#include "media/framecache.h"
#include "testsupport.h"

#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestFrameCache : public QObject
{
    Q_OBJECT
private slots:
    void prefetchedImagesAreServed()
    {
        QTemporaryDir dir;
        QStringList paths;
        for (int i = 0; i < 4; ++i) {
            paths << dir.filePath(QStringLiteral("f%1.png").arg(i));
            test::writeBytes(
                paths.last(),
                test::encode(cv::Mat(20 + i, 30, CV_8UC3, cv::Scalar::all(i * 40)), ".png"));
        }
        FrameCache cache(3);
        cache.prefetch(paths.mid(0, 2));
        const QImage first = cache.image(paths[0]);
        QCOMPARE(first.size(), QSize(30, 20));
        QCOMPARE(cache.image(paths[1]).size(), QSize(30, 21));
        QVERIFY(cache.contains(paths[0]));
        // Least recently used entries go first.
        cache.image(paths[2]);
        cache.image(paths[3]);
        QVERIFY(!cache.contains(paths[0]));
        QVERIFY(cache.contains(paths[3]));
    }

    void errorsAreReported()
    {
        QTemporaryDir dir;
        test::writeBytes(dir.filePath("bad.jpg"), "nope");
        FrameCache cache;
        cache.prefetch({dir.filePath("bad.jpg")});
        QString error;
        QVERIFY(cache.image(dir.filePath("bad.jpg"), &error).isNull());
        QVERIFY(!error.isEmpty());
    }
};

QTEST_GUILESS_MAIN(TestFrameCache)
#include "tst_framecache.moc"
