#include "detection/markersnap.h"
#include "testsupport.h"

#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
double worstCornerError(const Corners &a, const Corners &b)
{
    double worst = 0;
    for (int i = 0; i < 4; ++i)
        worst = std::max(worst, QLineF(a[i], b[i]).length());
    return worst;
}
} // namespace

// A drawn box (or four clicked corners) snaps to the marker's own corners when the detector,
// allowed to read only the chosen ID, finds that marker inside.
class TestMarkerSnap : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_frames;
    DetectorConfig m_config;

    QString path(const DemoFrame &f) const { return m_dir.filePath("demo/" + f.file); }

private slots:
    void initTestCase()
    {
        m_frames = test::makeDemo(m_dir.filePath("demo"));
        m_config.markers = *MarkerSet::preset("rcll");
    }

    // Loose boxes around sharp and blurred markers, drawn larger, smaller and shifted: the corners
    // come back close to the truth, in the printed orientation.
    void snapsToTheMarkersCorners_data()
    {
        QTest::addColumn<QString>("condition");
        QTest::addColumn<double>(
            "grow"); // px added on each side of the true box (negative: drawn inside)
        QTest::addColumn<double>("shift");
        for (const char *condition : {"sharp", "motion", "defocus"}) {
            QTest::addRow("%s, drawn loose", condition) << QString(condition) << 12.0 << 0.0;
            QTest::addRow("%s, drawn tight inside", condition) << QString(condition) << -6.0 << 0.0;
            QTest::addRow("%s, drawn off to one side", condition)
                << QString(condition) << 4.0 << 9.0;
        }
    }
    void snapsToTheMarkersCorners()
    {
        QFETCH(QString, condition);
        QFETCH(double, grow);
        QFETCH(double, shift);
        int tried = 0, snapped = 0;
        for (const DemoFrame &f : m_frames) {
            if (f.condition != condition)
                continue;
            for (const DemoMarker &m : f.markers) {
                if (!m.whitelisted || m.cut || m.occluded)
                    continue;
                ++tried;
                const QRectF drawn =
                    boundingBox(m.corners).adjusted(-grow + shift, -grow, grow + shift, grow);
                QString error;
                const std::optional<Corners> corners =
                    MarkerSnap::find(m_config, path(f), drawn, m.id, &error);
                QVERIFY2(error.isEmpty(), qPrintable(error));
                if (!corners)
                    continue;
                ++snapped;
                const QRectF truth = boundingBox(m.corners);
                if (qEnvironmentVariableIsSet("SNAP_DEBUG"))
                    qInfo("%s %d side %.0f err %.1f", qPrintable(f.file), m.id,
                          std::min(truth.width(), truth.height()),
                          worstCornerError(*corners, m.corners));
                // A streak of up to 30 px smears the corner itself: sharp corners within 3 % of the
                // side, blurred ones within 11 % (measured: up to 10.8 % on the demo's strongest
                // streaks).
                const double side = std::min(truth.width(), truth.height());
                const double tolerance =
                    condition == "sharp" ? std::max(2.0, 0.03 * side) : std::max(3.0, 0.11 * side);
                QVERIFY2(worstCornerError(*corners, m.corners) < tolerance,
                         qPrintable(QString("%1 marker %2: corners %3 px off")
                                        .arg(f.file)
                                        .arg(m.id)
                                        .arg(worstCornerError(*corners, m.corners))));
            }
        }
        if (qEnvironmentVariableIsSet("SNAP_DEBUG"))
            qInfo("%d of %d snapped", snapped, tried);
        QVERIFY(tried >= 3);
        // Every sharp marker; most blurred ones (those OpenCV alone misses are the point).
        QVERIFY2(snapped >= (condition == "sharp" ? tried : (tried * 2 + 2) / 3),
                 qPrintable(QString("%1 of %2 snapped").arg(snapped).arg(tried)));
    }

    // Another ID than the marker's, or a box on the background: nothing to snap to.
    void nothingWithoutThatMarker()
    {
        for (const DemoFrame &f : m_frames) {
            if (f.condition != "sharp" || f.markers.isEmpty() || !f.markers.first().whitelisted)
                continue;
            const DemoMarker &m = f.markers.first();
            const QRectF box = boundingBox(m.corners).adjusted(-10, -10, 10, 10);
            const int other = m.id == 101 ? 102 : 101;
            QVERIFY(!MarkerSnap::find(m_config, path(f), box, other));
            QVERIFY(!MarkerSnap::find(m_config, path(f), QRectF(2, 2, 40, 40), m.id));
            return;
        }
        QFAIL("no sharp demo frame with a marker of the set");
    }

    void aMissingImageIsAnError()
    {
        QString error;
        QVERIFY(!MarkerSnap::find(m_config, m_dir.filePath("gone.jpg"), QRectF(0, 0, 50, 50), 101,
                                  &error));
        QVERIFY2(error.contains("gone.jpg"), qPrintable(error));
    }
};

QTEST_MAIN(TestMarkerSnap)
#include "tst_markersnap.moc"
