// The text of markerlabel-cli(1): the page's sections around the commands' --help texts, in roff.
#include "manpage.h"

namespace markerlabel::cli {

namespace {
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
} // namespace

QString manPageOf(const QList<CommandHelp> &commands, const QString &exitCodes)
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
    for (const CommandHelp &c : commands) {
        page += QStringLiteral(".SS %1\n.B markerlabel\\-cli %1\n%2\n")
                    .arg(roffEscape(c.name), roffEscape(c.synopsis));
        page += roffOfHelp(c.help);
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
            .arg(roffEscape(exitCodes));
    return page;
}

} // namespace markerlabel::cli
