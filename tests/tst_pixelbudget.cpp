// The process's pixel budget: frames share it, a frame as large as the largest image allowed
// takes it whole (so such frames are detected one at a time), and every share comes back.
#include "media/imageio.h"
#include "media/pixelbudget.h"

#include <QTest>

#include <thread>

using namespace markerlabel;

class TestPixelBudget : public QObject
{
    Q_OBJECT
private slots:
    void framesShareTheBudget_data()
    {
        QTest::addColumn<qint64>("first");
        QTest::addColumn<qint64>("second");
        QTest::addColumn<bool>("together");
        const qint64 hd = 1280 * 720;
        QTest::newRow("two camera frames") << hd << hd << true;
        QTest::newRow("a camera frame beside the largest image") << hd << kMaxImagePixels << false;
        QTest::newRow("two halves of the budget")
            << kMaxImagePixels / 2 << kMaxImagePixels / 2 << true;
        QTest::newRow("a frame larger than the budget takes it whole")
            << 4 * kMaxImagePixels << qint64(1) << false;
        QTest::newRow("no pixels still hold a share") << qint64(0) << kMaxImagePixels << false;
    }
    void framesShareTheBudget()
    {
        QFETCH(qint64, first);
        QFETCH(qint64, second);
        QFETCH(bool, together);
        PixelBudget budget(kMaxImagePixels);
        {
            const PixelBudget::Lease held = budget.acquire(first);
            QCOMPARE(budget.tryAcquire(second).has_value(), together);
        }
        // Given back: the second fits now, alone.
        QVERIFY(budget.tryAcquire(second).has_value());
        QVERIFY(budget.tryAcquire(kMaxImagePixels).has_value());
    }

    // A frame waiting for its share gets it when the frame before it is done.
    void aWaitingFrameGoesOnWhenTheShareComesBack()
    {
        PixelBudget budget(100);
        std::optional<PixelBudget::Lease> held(budget.acquire(100));
        bool got = false;
        std::thread waiting([&] {
            const PixelBudget::Lease lease = budget.acquire(60);
            got = true;
        });
        held.reset();
        waiting.join();
        QVERIFY(got);
        QVERIFY(budget.tryAcquire(100).has_value());
    }

    void theSharedBudgetHoldsTheLargestImage()
    {
        QCOMPARE(PixelBudget::shared().capacity(), kMaxImagePixels);
    }
};

QTEST_GUILESS_MAIN(TestPixelBudget)
#include "tst_pixelbudget.moc"
