#pragma once

#include "domain/records.h"

#include <QString>
#include <QStringList>

namespace markerlabel {

struct DuplicateFrame {
    QString path;     // the new file
    QString original; // the file (in the project or earlier in the same import) it repeats
};

// Finds new images whose bytes repeat an image the project already has (or an earlier new one):
// a dataset exported into an input folder, a copied folder imported twice. Sizes are compared
// first (one stat per file); only files of equal size are hashed, so a typical import reads no
// extra bytes. Any thread.
class DuplicateFinder
{
public:
    // Returns, in the order of `candidates`, those that duplicate a file before them or in
    // `existing`.
    static QList<DuplicateFrame> find(const QStringList &existing, const QStringList &candidates);
    // `frames` without the still images that repeat one of `existing` (or an earlier one of
    // `frames`); each dropped one is named in `notes`. Video frames are kept: a robot standing
    // still records identical frames, and a sequence needs them all.
    static QList<NewFrame> withoutDuplicates(const QStringList &existing,
                                             const QList<NewFrame> &frames, QStringList *notes);
};

} // namespace markerlabel
