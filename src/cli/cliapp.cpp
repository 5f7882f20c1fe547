#include "cliapp.h"

#include "clicommon.h"
#include "detection/framedetector.h"
#include "manpage.h"

#include <QSaveFile>

#include <csignal>
#include <cstdio>

namespace markerlabel {

using namespace cli;

namespace {
struct Command {
    const char *name;
    const char *synopsis;
    const char *summary;
    int (*run)(const QStringList &args);
};

const Command commands[] = {
    {"annotate", "INPUT... --project FILE",
     "import frames and label the markers ArUco detection finds", runAnnotate},
    {"bag-info", "BAG...", "list a ROS bag's image topics (encoding, count, size, time span)",
     runBagInfo},
    {"report", "--project FILE --out FILE", "write the project's JSON report", runReport},
    {"summary", "--project FILE", "print what a project holds", runSummary},
    {"merge", "PART... --project FILE", "merge shard projects into one", runMerge},
    {"export", "--project FILE --out DIR", "write an Ultralytics YOLO dataset", runExport},
    {"import-yolo", "DIR --project FILE", "read a YOLO dataset as accepted labels", runImportYolo},
    {"sweep", "--project FILE (--model M.onnx | --predictions DIR) --out DIR",
     "recognition and misidentification vs confidence threshold, next to OpenCV", runSweep},
    {"assist", "--project FILE --model M.onnx [--frames flagged|unlabelled|all] [--conf T]",
     "let a trained model propose labels where ArUco failed (suggestions only)", runAssist},
    {"demo", "DIR [--seed N] [--backgrounds FOLDER [--frames N]]",
     "render the synthetic demo set with ground truth", runDemo},
    {"man", "", "print the manual page (roff): man -l <(markerlabel-cli man)", nullptr},
};

const char *const description =
    "Auto-annotation and review of ArUco markers for YOLO training sets.";
const char *const exitCodes =
    "0 all good, 1 some inputs failed (each is named on stderr; the rest was done), 2 usage error.";

QString overview()
{
    QString text = QStringLiteral("Usage: markerlabel-cli COMMAND [OPTIONS]\n       "
                                  "markerlabel-cli --version\n\n%1\n\nCommands:\n")
                       .arg(QLatin1String(description));
    for (const Command &c : commands) {
        const QString head =
            QStringLiteral("%1 %2").arg(QLatin1String(c.name), QLatin1String(c.synopsis)).trimmed();
        text += head.size() <= 34
                    ? QStringLiteral("  %1 %2\n").arg(head, -34).arg(QLatin1String(c.summary))
                    : QStringLiteral("  %1\n  %2 %3\n")
                          .arg(head, QString(34, u' '), QLatin1String(c.summary));
    }
    text += QStringLiteral(
                "\nRun 'markerlabel-cli COMMAND --help' for a command's options.\nExit codes: %1")
                .arg(QLatin1String(exitCodes));
    return text;
}

// The manual page: the CLI's own --help texts, command by command.
QString manPage()
{
    QList<CommandHelp> helps;
    for (const Command &c : commands) {
        if (!c.run)
            continue;
        QString help;
        helpCapture = &help;
        c.run({QLatin1String(c.name), QStringLiteral("--help")});
        helpCapture = nullptr;
        helps.append({QLatin1String(c.name), QLatin1String(c.synopsis), help});
    }
    return manPageOf(helps, QLatin1String(exitCodes));
}

int runMan(const QStringList &args)
{
    QCommandLineParser parser;
    const QCommandLineOption out(
        QStringLiteral("out"), QStringLiteral("Write the page to FILE instead of standard output."),
        QStringLiteral("FILE"));
    parser.addOption(out);
    if (int code = parse(parser, QStringLiteral("man"),
                         QStringLiteral("Print the manual page of markerlabel-cli (roff)."), args);
        code >= 0)
        return code;
    const QByteArray page = manPage().toUtf8();
    if (!parser.isSet(out)) {
        std::fwrite(page.constData(), 1, size_t(page.size()), stdout);
        return kOk;
    }
    QSaveFile file(parser.value(out));
    if (!file.open(QIODevice::WriteOnly) || file.write(page) != page.size() || !file.commit()) {
        printErr(QStringLiteral("markerlabel-cli man: cannot write %1: %2")
                     .arg(parser.value(out), file.errorString()));
        return kInputsFailed;
    }
    return kOk;
}
} // namespace

int CliApp::run(const QStringList &arguments)
{
    std::signal(SIGINT, [](int) { interrupted.store(true); });
    std::signal(SIGTERM, [](int) { interrupted.store(true); });
    const QStringList args = arguments.mid(1);
    if (args.isEmpty()) {
        printErr(overview());
        return kUsage;
    }
    const QString command = args.first();
    if (command == QLatin1String("help") && args.size() > 1) // help COMMAND = COMMAND --help
        return run({arguments.first(), args[1], QStringLiteral("--help")});
    if (command == QLatin1String("--help") || command == QLatin1String("-h") ||
        command == QLatin1String("help")) {
        printOut(overview());
        return kOk;
    }
    if (command == QLatin1String("--version") || command == QLatin1String("-v")) {
        printOut(QStringLiteral("markerlabel-cli %1 (OpenCV %2, Qt %3)")
                     .arg(QStringLiteral(MARKERLABEL_VERSION), openCvVersion(),
                          QString::fromLatin1(qVersion())));
        return kOk;
    }
    if (command == QLatin1String("man"))
        return runMan(args);
    for (const Command &c : commands)
        if (c.run && command == QLatin1String(c.name))
            return c.run(args);
    printErr(
        QStringLiteral("markerlabel-cli: unknown command '%1'\n\n%2").arg(command, overview()));
    return kUsage;
}

} // namespace markerlabel
