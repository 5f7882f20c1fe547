#pragma once

#include "export/yoloformat.h"

#include <QStringList>

namespace markerlabel {

// Checks a written dataset the way Ultralytics will before training: data.yaml readable with
// nc matching names, every split listed exists and is non-empty (train and val required), each
// image readable and over 9 px per side, each label file derivable from its image path, every
// line with the format's column count, values in [0, 1], class < nc, no duplicate rows.
class DatasetValidator
{
public:
    // Returns the problems found (at most `limit`), each naming the file and line.
    static QStringList validate(const QString &datasetDir, YoloFormat format, int limit = 20);
};

} // namespace markerlabel
