#include "clicommon.h"

#include "export/yoloimporter.h"
#include "media/importer.h"

#include <QFileInfo>

namespace markerlabel::cli {

int runImportYolo(const QStringList &args)
{
    const QString cmd = QStringLiteral("import-yolo");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("DIR"),
                                 QStringLiteral("YOLO dataset folder (data.yaml or classes.txt)."));
    const QCommandLineOption project(QStringLiteral("project"),
                                     QStringLiteral("Project file (created if missing)."),
                                     QStringLiteral("FILE"));
    parser.addOption(project);
    if (int code =
            parse(parser, cmd,
                  QStringLiteral("Read a YOLO dataset into a project as accepted labels."), args);
        code >= 0)
        return code;
    if (parser.positionalArguments().size() != 1 || !parser.isSet(project))
        return usageError(cmd, QStringLiteral("give one DIR and --project FILE"));
    ProjectStore store;
    QString error;
    const bool existed = QFileInfo::exists(parser.value(project));
    if (!store.open(parser.value(project), ProjectStore::OpenMode::CreateIfMissing, &error)) {
        printErr(QStringLiteral("markerlabel-cli import-yolo: %1").arg(error));
        return kInputsFailed;
    }
    YoloImportSummary summary;
    if (!YoloImporter::import(&store, parser.positionalArguments().first(), &summary, &error,
                              [] { return !interrupted.load(); })) {
        printErr(QStringLiteral("markerlabel-cli import-yolo: %1").arg(error));
        discardIfEmptyAndNew(store, existed);
        return kInputsFailed;
    }
    discardIfEmptyAndNew(store, existed);
    for (const QString &p : summary.problems)
        printErr(p);
    for (const QString &note : summary.notes)
        printErr(note);
    printOut(QStringLiteral("imported %1 frames (%2 labels, %3 backgrounds); %4 were already in "
                            "the project; %5 skipped")
                 .arg(summary.frames)
                 .arg(summary.labels)
                 .arg(summary.backgrounds)
                 .arg(summary.alreadyInProject)
                 .arg(summary.problems.size()));
    return summary.problems.isEmpty() ? kOk : kInputsFailed;
}

} // namespace markerlabel::cli
