#pragma once

#include "project/projectstore.h"

#include <QStringList>

namespace markerlabel {

struct YoloImportSummary {
    int frames = 0;
    int labels = 0;
    int backgrounds = 0;
    int alreadyInProject = 0;
    QStringList problems; // files skipped, each named with the line
};

// Reads an Ultralytics YOLO dataset (data.yaml or classes.txt; all splits; detect, obb or pose
// lines) into a project as reviewed frames with accepted labels, keeping each frame's split.
// Class names map to marker IDs: a name that is an integer is the ID, otherwise it must be a
// class name of the project's marker set (RCLL names such as C-CS1-O by default).
class YoloImporter
{
public:
    static bool import(ProjectStore *store, const QString &datasetDir, YoloImportSummary *summary, QString *error);
};

} // namespace markerlabel
