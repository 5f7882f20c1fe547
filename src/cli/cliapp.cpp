#include "cliapp.h"

#include "clicommon.h"
#include "detection/framedetector.h"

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
    {"report", "--project FILE --out FILE", "write the project's JSON report", runReport},
    {"summary", "--project FILE", "print what a project holds", runSummary},
    {"merge", "PART... --project FILE", "merge shard projects into one", runMerge},
    {"export", "--project FILE --out DIR", "write an Ultralytics YOLO dataset", runExport},
    {"import-yolo", "DIR --project FILE", "read a YOLO dataset as accepted labels", runImportYolo},
    {"sweep", "--project FILE (--model M.onnx | --predictions DIR) --out DIR",
     "recognition and misidentification vs confidence threshold, next to OpenCV", runSweep},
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

// roff needs its backslash, a leading dot or quote and hyphens in option names escaped.
QString roffEscape(QString text)
{
    text.replace(u'\\', QLatin1String("\\e"));
    text.replace(u'-', QLatin1String("\\-"));
    if (text.startsWith(u'.') || text.startsWith(u'\''))
        text.prepend(QLatin1String("\\&"));
    return text;
}

// One command's --help text as man page paragraphs: options and arguments as tagged items.
QString roffOfHelp(const QString &help)
{
    QString out;
    QString item;
    const QStringList lines = help.split(u'\n');
    for (qsizetype i = 1; i < lines.size();
         ++i) { // line 0, the usage line, is the subsection title
        const QString &line = lines[i];
        if (line.trimmed().isEmpty())
            continue;
        if (!line.startsWith(u' ')) { // "Options:", "Arguments:" or the description
            out += line.endsWith(u':') ? QStringLiteral(".PP\n\\fI%1\\fR\n").arg(roffEscape(line))
                                       : QStringLiteral(".PP\n%1\n").arg(roffEscape(line));
            continue;
        }
        const QString trimmed = line.trimmed();
        const qsizetype gap = trimmed.indexOf(QLatin1String("  "));
        if (line.startsWith(QLatin1String("  ")) && !line.startsWith(QLatin1String("   ")) &&
            gap > 0) {
            out += QStringLiteral(".TP\n\\fB%1\\fR\n%2\n")
                       .arg(roffEscape(trimmed.left(gap)), roffEscape(trimmed.mid(gap).trimmed()));
        } else if (line.startsWith(QLatin1String("  ")) && !line.startsWith(QLatin1String("   "))) {
            out += QStringLiteral(".TP\n\\fB%1\\fR\n")
                       .arg(roffEscape(trimmed)); // a term too long for its column
        } else {
            out += roffEscape(trimmed) + u'\n'; // continuation of the item above
        }
    }
    return out;
}

QString manPage()
{
    QString page =
        QStringLiteral(
            ".TH MARKERLABEL\\-CLI 1 \"\" \"markerlabel-cli %1\" \"User Commands\"\n"
            ".SH NAME\nmarkerlabel\\-cli \\- %2\n"
            ".SH SYNOPSIS\n.B markerlabel\\-cli\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n.br\n"
            ".B markerlabel\\-cli\n\\-\\-version | \\-\\-help\n"
            ".SH DESCRIPTION\n"
            "Runs every step of MarkerLabel without a display: import frames and videos into a "
            "project, "
            "label ArUco markers automatically, merge shards of parallel runs, export Ultralytics "
            "YOLO datasets, "
            "import them back, and evaluate a trained model against the confidence threshold. "
            "Projects are SQLite files shared with the \\fBmarkerlabel\\fR review application.\n"
            ".SH COMMANDS\n")
            .arg(QStringLiteral(MARKERLABEL_VERSION),
                 roffEscape(QStringLiteral(
                     "auto-annotation and review of ArUco markers for YOLO training sets")));
    for (const Command &c : commands) {
        if (!c.run)
            continue;
        QString help;
        helpCapture = &help;
        c.run({QLatin1String(c.name), QStringLiteral("--help")});
        helpCapture = nullptr;
        page += QStringLiteral(".SS %1\n.B markerlabel\\-cli %1\n%2\n")
                    .arg(roffEscape(QLatin1String(c.name)), roffEscape(QLatin1String(c.synopsis)));
        page += roffOfHelp(help);
    }
    page +=
        QStringLiteral(
            ".SH PARALLEL RUNS\n"
            "A large collection is split into \\fIn\\fR shards that run at once, each with a "
            "project of its own, "
            "and merged afterwards:\n"
            ".PP\n.nf\n"
            "parallel markerlabel\\-cli annotate /data/frames \\-\\-project part{}.mlproj "
            "\\-\\-shard {}/8 ::: $(seq 8)\n"
            "markerlabel\\-cli merge \\-\\-project all.mlproj part*.mlproj\n"
            ".fi\n"
            ".SH EXIT STATUS\n%1\n"
            ".SH ENVIRONMENT\n"
            ".TP\n.B QT_QPA_PLATFORM\nQt platform plugin; \\fBoffscreen\\fR unless set, so no "
            "display is needed.\n"
            ".SH FILES\n"
            ".TP\n.I PROJECT.mlproj\nThe project (SQLite); a lock on the file itself (not on its "
            "name) keeps a second writing process out, "
            "\\fIPROJECT.mlproj.frames/\\fR holds frames extracted from videos.\n"
            ".SH SEE ALSO\n\\fBmarkerlabel\\fR(1), the user guide in /usr/share/doc/markerlabel.\n")
            .arg(roffEscape(QLatin1String(exitCodes)));
    return page;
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
