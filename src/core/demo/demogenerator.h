#pragma once

#include "domain/types.h"

#include <QSize>
#include <QString>

#include <functional>

namespace markerlabel {

struct DemoOptions {
    quint64 seed = 1;
    int stills = 52;   // unrelated photos, named as a numbered series (IMG_0001.jpg, ...)
    int sequences = 2; // a camera moving past markers, blur strongest in the middle
    int sequenceLength = 12;
    QSize size{1280, 720};
};

struct DemoMarker {
    int id = 0;
    Corners corners{};
    bool whitelisted = true; // false for a marker outside the RCLL set
    bool cut = false;        // partly outside the image: not readable, but its frame wants a look
    bool occluded = false;   // partly covered by something in front of it
};

struct DemoFrame {
    QString file;      // relative to the demo folder
    QString condition; // sharp | motion | defocus | negative
    double motionLength = 0;
    double motionAngle = 0;
    double defocusRadius = 0;
    int sequence = 0; // 0 for stills
    QList<DemoMarker> markers;
};

// Frames that look like a robot's camera: crops of real photographs as backgrounds, markers on
// light plates in perspective, lighting gradients, sensor noise, JPEG, motion blur up to 30 px and
// defocus up to radius 8, partial occlusion, markers cut by the image border, foreign IDs of the
// same dictionary. For measuring the detector on data it was not tuned on (see docs/detection.md).
struct CameraSetOptions {
    quint64 seed = 1;
    int frames = 120;  // stills
    int sequences = 2; // camera passes, as in the demo set, over a photograph
    int sequenceLength = 12;
    QSize size{1280, 720};
    QStringList backgrounds; // photographs (files); at least one
};

// Renders a deterministic synthetic RCLL data set (DICT_ARUCO_ORIGINAL) with exact ground truth
// in DIR/ground_truth.json: perspective, uneven light, noise, JPEG, motion blur and defocus,
// negatives and marker-like distractors, and short sequences. Same seed, same bytes.
class DemoGenerator
{
public:
    using Progress = std::function<void(int done, int total)>;
    static QList<DemoFrame> generate(const QString &dir, const DemoOptions &options, QString *error,
                                     const Progress &progress = {});
    // The camera-like evaluation set into DIR (stills in camera/, passes in camera_pass_a|b/).
    static QList<DemoFrame> generateCameraSet(const QString &dir, const CameraSetOptions &options,
                                              QString *error, const Progress &progress = {});
    // Photographs usable as backgrounds under `folder` (JPEG/PNG, at least 320 px each way, and
    // not an image of markers or calibration patterns by its name), sorted for determinism.
    static QStringList backgroundPhotos(const QString &folder);
    static QList<DemoFrame> readGroundTruth(const QString &dir, QString *error);
};

} // namespace markerlabel
