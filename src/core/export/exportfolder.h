#pragma once

#include "export/datasetexporter.h"
#include "files/outputfolder.h"

#include <QSet>

#include <optional>

// The dataset folder before an export writes into it: what is there, what is the earlier
// export's, which names the new files get, and the folder made ready. Used by
// DatasetExporter::write (datasetwriter.cpp) only.
namespace markerlabel::exportfolder {

// What is in the folder before an export writes: the earlier export's files that are still its
// own (and may go), those it must keep, and whether anything else is there.
struct FolderState {
    std::optional<ExportManifest> previous;
    QList<ManifestFile> removable;
    QSet<QString> removableNames;
    QStringList kept;      // listed by the earlier export but changed since: not ours any more
    QStringList leftovers; // our temporaries from a killed export
};

// The files one exported image brings: the image, its labels, and its variants.
QStringList filesOf(const ExportOptions &options, const ExportItem &item, const QString &name);
bool inspectFolder(const OutputFolder &folder, const ExportOptions &options, FolderState *state,
                   QString *error);
// The first of the project's images inside the folder (and how many), or empty.
QString protectedInside(const OutputFolder &folder, const ExportPlan &plan, int *count);
QList<QString> chooseNames(const OutputFolder &folder, const ExportOptions &options,
                           const ExportPlan &plan, const FolderState &state, QStringList *renamed);
bool prepareOutput(OutputFolder &folder, const ExportOptions &options, const ExportPlan &plan,
                   const FolderState &state, const QStringList &planned, qint64 startedNs,
                   QString *error);

} // namespace markerlabel::exportfolder
