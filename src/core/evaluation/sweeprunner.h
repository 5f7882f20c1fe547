#pragma once

#include "evaluation/sweep.h"
#include "project/projectstore.h"

#include <functional>

namespace markerlabel {

enum class SweepFrames { Test, Reviewed, Export };

struct SweepRequest {
    QString model;          // an Ultralytics ONNX export, or
    QString predictionsDir; // a folder of `yolo predict save_txt=True save_conf=True` files
    SweepFrames frames = SweepFrames::Test;
    QString exportDir;      // with SweepFrames::Export: that export's test split; its data.yaml names classes
    SweepOptions options;
    double nmsIou = 0.7;    // Ultralytics' default
};

// Runs a sweep on a project: picks the frames and their reviewed labels as ground truth, gets
// the model's detections (inference once, at the lowest threshold, cached in the project) and
// the OpenCV baseline's (cached too), then Sweep::run. Call on the store's thread; `progress`
// returning false cancels.
class SweepRunner
{
public:
    using Progress = std::function<bool(const QString &what, int done, int total)>;
    static bool run(ProjectStore *store, const SweepRequest &request, SweepResult *result, QStringList *problems,
                    QString *error, const Progress &progress = {});
};

} // namespace markerlabel
