#include "clicommon.h"

#include "files/outputguard.h"
#include "project/reportwriter.h"

namespace markerlabel::cli {

int runReport(const QStringList &args)
{
    const QString cmd = QStringLiteral("report");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."),
                                     QStringLiteral("FILE"));
    const QCommandLineOption out(QStringLiteral("out"), QStringLiteral("JSON file to write."),
                                 QStringLiteral("FILE"));
    const QCommandLineOption format(
        QStringLiteral("format"),
        QStringLiteral("json (default): one document; jsonl: one JSON object a line (a header, "
                       "each frame, the summary last), streamed for projects of any size. Both "
                       "follow docs/formats/report.schema.json."),
        QStringLiteral("json|jsonl"), QStringLiteral("json"));
    parser.addOption(project);
    parser.addOption(out);
    parser.addOption(format);
    if (int code = parse(parser, cmd, QStringLiteral("Write the JSON report of a project."), args);
        code >= 0)
        return code;
    if (!parser.isSet(project) || !parser.isSet(out))
        return usageError(cmd, QStringLiteral("--project FILE and --out FILE are required"));
    const QString kind = parser.value(format);
    if (kind != u"json" && kind != u"jsonl")
        return usageError(cmd, QStringLiteral("--format is json or jsonl, not '%1'").arg(kind));
    ProjectStore store;
    QString error;
    const bool ok =
        openForReading(store, parser.value(project), &error) &&
        OutputGuard::checkFile(parser.value(out), protectedFilesOf(store), &error) &&
        (kind == u"jsonl"
             ? ReportWriter::writeLines(store, {}, parser.value(out), &error)
             : ReportWriter::write(ReportWriter::build(store), parser.value(out), &error));
    if (!ok) {
        printErr(QStringLiteral("markerlabel-cli report: %1").arg(error));
        return kInputsFailed;
    }
    return kOk;
}

int runSummary(const QStringList &args)
{
    const QString cmd = QStringLiteral("summary");
    QCommandLineParser parser;
    const QCommandLineOption project(QStringLiteral("project"), QStringLiteral("Project file."),
                                     QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code = parse(parser, cmd, QStringLiteral("Print what a project holds."), args);
        code >= 0)
        return code;
    if (!parser.isSet(project))
        return usageError(cmd, QStringLiteral("--project FILE is required"));
    ProjectStore store;
    QString error;
    if (!openForReading(store, parser.value(project), &error)) {
        printErr(QStringLiteral("markerlabel-cli summary: %1").arg(error));
        return kInputsFailed;
    }
    printSummary(store);
    return kOk;
}

} // namespace markerlabel::cli
