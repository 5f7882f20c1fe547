#pragma once

#include "domain/records.h"

#include <QString>
#include <QStringList>

namespace markerlabel {

// A frame the project holds: where its image is and, for a bag frame, which message it is.
struct KnownFrame {
    QString absolutePath;
    std::optional<BagOrigin> bag;
};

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
    // `frames`), and without the bag messages already imported through another name of their
    // recording; each dropped one is named in `notes`. Video frames are kept: a robot standing
    // still records identical frames, and a sequence needs them all.
    static QList<NewFrame> withoutDuplicates(const QList<KnownFrame> &existing,
                                             const QList<NewFrame> &frames, QStringList *notes);
    // The frames of `frames` that are a bag message of `existing` (or of an earlier frame of
    // `frames`) again: the same record time, stored as the same bytes (whatever its topic). One
    // recording can reach a project under several identities (a split bag's folder and one of its
    // files, a bag given twice, a bag that grew under another name); its messages must not.
    static QList<DuplicateFrame> repeatedBagMessages(const QList<KnownFrame> &existing,
                                                     const QList<NewFrame> &frames);
};

} // namespace markerlabel
