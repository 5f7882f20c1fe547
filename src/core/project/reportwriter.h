#pragma once

#include "project/projectstore.h"

#include <QJsonObject>

namespace markerlabel {

struct ReportProblem {
    QString file;
    QString message;
};

// The JSON report of a project (the CLI contract, docs/formats/report.schema.json): what it is
// and where its files lie ("root"), one entry per annotated frame with its image's path as stored
// (relative to the root), labels, flags and origin, the frames that failed under "errors", and a
// summary. `writeLines` streams the same as JSON Lines, one frame a line (a header first, the
// summary last), in flat memory for projects of any size. Store's thread.
class ReportWriter
{
public:
    static constexpr int kVersion = 2;
    static QJsonObject build(const ProjectStore &store,
                             const QList<ReportProblem> &importProblems = {});
    static bool write(const QJsonObject &report, const QString &path, QString *error);
    static bool writeLines(const ProjectStore &store, const QList<ReportProblem> &importProblems,
                           const QString &path, QString *error);
};

} // namespace markerlabel
