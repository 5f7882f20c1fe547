#pragma once

// What the detector's tests share: a detector for a marker set, a still of the camera-like set
// rendered on demand, the check that a marker nobody read is flagged where it is, and the full
// demo set for the tests that run over it.

#include "detection/arucoadapter.h"
#include "detection/framedetector.h"
#include "media/blur.h"
#include "testsupport.h"
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

Q_DECLARE_METATYPE(std::vector<cv::Point2f>)

namespace markerlabel::test {

// Whether `d` has a hint for `reason` whose centre lies on the marker at `corners`: the person
// is shown where to look.
inline bool hasHintOn(const FrameDetection &d, const QString &reason,
                      const std::vector<cv::Point2f> &corners)
{
    for (const ReviewHint &h : d.hints) {
        const QPointF c = (h.corners[0] + h.corners[1] + h.corners[2] + h.corners[3]) / 4;
        if (h.reason == reason &&
            cv::pointPolygonTest(corners, cv::Point2f(float(c.x()), float(c.y())), false) > 0)
            return true;
    }
    return false;
}

inline std::unique_ptr<FrameDetector> detectorFor(const MarkerSet &markers,
                                                  const QString &passes = QStringLiteral("default"))
{
    DetectorConfig config;
    config.markers = markers;
    config.passes = passes;
    QString error;
    auto detector = FrameDetector::create(config, &error);
    if (!detector)
        qFatal("%s", qPrintable(error));
    return detector;
}

class DetectorFixture
{
protected:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_demo;

    // Still `still` of the camera set of `seed`, rendered into the test's directory (the first
    // stills of a seed render as in the whole set): false where it could not be rendered.
    bool renderCameraStill(int seed, int still, DemoFrame &frame, QString &file)
    {
        CameraSetOptions options;
        options.seed = quint64(seed);
        options.frames = still;
        options.sequences = 0;
        // (opencv-doc, which scripts/install-deps.sh installs, holds the photographs.)
        options.backgrounds = DemoGenerator::backgroundPhotos(
            QStringLiteral("/usr/share/doc/opencv-doc/examples/data"));
        if (options.backgrounds.isEmpty())
            return false;
        const QString dir = m_dir.filePath(QStringLiteral("camera-%1").arg(seed));
        QString error;
        const QList<DemoFrame> frames = DemoGenerator::generateCameraSet(dir, options, &error);
        if (frames.size() < still) {
            qWarning("%s", qPrintable(error));
            return false;
        }
        frame = frames[still - 1];
        file = QDir(dir).filePath(frame.file);
        return true;
    }

    // No pass reads `marker` of `frame` (no label lies on it, and nothing is labelled with an ID
    // the frame does not hold), yet the frame is flagged with `reason` where the marker is.
    void verifyUnreadAndFlaggedThere(const DemoFrame &frame, const QString &file,
                                     const DemoMarker &marker, const QString &reason)
    {
        std::vector<cv::Point2f> corners;
        for (const QPointF &p : marker.corners)
            corners.emplace_back(float(p.x()), float(p.y()));
        const FrameDetection d =
            detectorFor(*MarkerSet::preset("rcll"), "robust")->detectFile(1, file);
        QSet<int> truth;
        for (const DemoMarker &m : frame.markers)
            truth.insert(m.id);
        for (const Label &l : d.labels) {
            QVERIFY2(truth.contains(l.markerId), qPrintable(QString::number(l.markerId)));
            const QPointF c = l.box.center();
            QVERIFY2(cv::pointPolygonTest(corners, cv::Point2f(float(c.x()), float(c.y())), false) <
                         0,
                     "read after all: not tested");
        }
        QVERIFY2(hasHintOn(d, reason, corners), qPrintable(d.flags.join(u',')));
        QVERIFY(d.flags.contains("needs_review"));
    }

    // The marker `id` of `frame` that `matches` (the first; null if none).
    static const DemoMarker *markerOf(
        const DemoFrame &frame, int id,
        const std::function<bool(const DemoMarker &)> &matches = [](const DemoMarker &) {
            return true;
        })
    {
        for (const DemoMarker &m : frame.markers)
            if (m.id == id && matches(m))
                return &m;
        return nullptr;
    }

    void setUpOnce(bool withDemo)
    {
        QVERIFY(m_dir.isValid());
        if (withDemo)
            m_demo = test::makeDemo(m_dir.filePath("demo"), true);
    }
};

} // namespace markerlabel::test
