#pragma once

#include "project/projectstore.h"

#include <QJsonObject>

namespace markerlabel {

struct ReportProblem {
    QString file;
    QString message;
};

// The JSON report of a project (the CLI contract): one entry per annotated frame, plus a summary.
// Frames that failed appear under "errors" with their message instead.
class ReportWriter
{
public:
    static QJsonObject build(const ProjectStore &store,
                             const QList<ReportProblem> &importProblems = {});
    static bool write(const QJsonObject &report, const QString &path, QString *error);
};

} // namespace markerlabel
