#pragma once

#include "project/projectstore.h"

#include <QStringList>

#include <functional>

namespace markerlabel {

struct YoloImportSummary {
    int frames = 0;
    int labels = 0;
    int backgrounds = 0;
    int alreadyInProject = 0;
    QStringList problems; // files skipped, each named with the line
    QStringList notes; // what the user should know but is no failure (which folder was read, ...)
    int duplicateLines = 0; // identical label lines, read once
};

// Reads an Ultralytics YOLO dataset (data.yaml or classes.txt; all splits; detect, obb or pose
// lines) into a project as reviewed frames with accepted labels, keeping each frame's split.
// Split folders are found as Ultralytics finds them (relative to `path:`, a missing "../" prefix
// dropped, as Roboflow exports need); a split folder that is missing is an error naming it. Only
// regular files are read, label files up to kMaxLabelFileBytes.
// Class names map to marker IDs: a name that is an integer is the ID, otherwise it must be a
// class name of the project's marker set (RCLL names such as C-CS1-O by default).
class YoloImporter
{
public:
    static constexpr qint64 kMaxLabelFileBytes = 16LL << 20;
    // `keepGoing` is asked before each image; false stops (what was imported stays).
    static bool import(ProjectStore *store, const QString &datasetDir, YoloImportSummary *summary,
                       QString *error, const std::function<bool()> &keepGoing = {});
};

} // namespace markerlabel
