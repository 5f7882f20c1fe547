#pragma once

#include "project/types.h"

#include <QSize>
#include <QString>

#include <functional>

namespace markerlabel {

struct DemoOptions {
    quint64 seed = 1;
    int stills = 52;         // unrelated photos, named as a numbered series (IMG_0001.jpg, ...)
    int sequences = 2;       // a camera moving past markers, blur strongest in the middle
    int sequenceLength = 12;
    QSize size{1280, 720};
};

struct DemoMarker {
    int id = 0;
    Corners corners{};
    bool whitelisted = true; // false for a marker outside the RCLL set
};

struct DemoFrame {
    QString file; // relative to the demo folder
    QString condition; // sharp | motion | defocus | negative
    double motionLength = 0;
    double motionAngle = 0;
    double defocusRadius = 0;
    int sequence = 0; // 0 for stills
    QList<DemoMarker> markers;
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
    static QList<DemoFrame> readGroundTruth(const QString &dir, QString *error);
};

} // namespace markerlabel
