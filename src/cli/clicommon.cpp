#include "clicommon.h"

#include "progressprinter.h"

#include <QEventLoop>
#include <QFile>
#include <QTimer>

#include <cstdio>
#include <memory>

namespace markerlabel::cli {

std::atomic<bool> interrupted{false};

namespace {
const QString kNotUtf8Name =
    QStringLiteral("the name is not valid UTF-8 (or holds U+FFFD, which stands in for bytes "
                   "that are not), so it cannot be told from other names; rename it");
} // namespace
QString *helpCapture = nullptr;

// A message is one line: control characters a file or topic name brings (a newline, a terminal's
// escape sequence) are shown as \xNN instead of acting.
void printErr(const QString &text)
{
    QString line;
    line.reserve(text.size());
    for (const QChar c : text)
        line += c.unicode() < 0x20 || c.unicode() == 0x7f
                    ? QStringLiteral("\\x%1").arg(c.unicode(), 2, 16, QChar(u'0'))
                    : QString(c);
    std::fprintf(stderr, "%s\n", qPrintable(line));
}
void printOut(const QString &text)
{
    std::fprintf(stdout, "%s\n", qPrintable(text));
}

int usageError(const QString &command, const QString &message)
{
    printErr(QStringLiteral("markerlabel-cli %1: %2").arg(command, message));
    printErr(QStringLiteral("Try 'markerlabel-cli %1 --help'.").arg(command));
    return kUsage;
}

// Parses `args` (starting with the subcommand). Returns -1 to go on, or an exit code.
int parse(QCommandLineParser &parser, const QString &command, const QString &description,
          const QStringList &args)
{
    parser.setApplicationDescription(description);
    const QCommandLineOption help(QStringList{QStringLiteral("h"), QStringLiteral("help")},
                                  QStringLiteral("Show this help."));
    parser.addOption(help);
    QStringList withProgram = args;
    withProgram[0] = QStringLiteral("markerlabel-cli %1").arg(command);
    if (!parser.parse(withProgram))
        return usageError(command, parser.errorText());
    // An option's name of a file that is not UTF-8 reaches Qt with its bytes replaced: taken as
    // it came, it would name another file (two such names, the same one).
    for (const QString &name : parser.optionNames())
        for (const QString &value : parser.values(name))
            if (value.contains(QChar::ReplacementCharacter))
                return usageError(command,
                                  QStringLiteral("--%1 '%2': %3").arg(name, value, kNotUtf8Name));
    // So does a file named as an argument; annotate names such inputs and goes on with the rest.
    if (command != QLatin1String("annotate"))
        for (const QString &value : parser.positionalArguments())
            if (value.contains(QChar::ReplacementCharacter))
                return usageError(command, QStringLiteral("'%1': %2").arg(value, kNotUtf8Name));
    if (parser.isSet(help)) {
        // Qt names the program by argv[0]; the usage line should name the command.
        QString text = parser.helpText();
        const qsizetype firstLineEnd = text.indexOf(u'\n');
        const QString firstLine = text.left(firstLineEnd);
        const qsizetype options = firstLine.indexOf(QLatin1String(" [options]"));
        if (firstLine.startsWith(QLatin1String("Usage: ")) && options > 0)
            text.replace(0, options, QStringLiteral("Usage: markerlabel-cli %1").arg(command));
        if (helpCapture)
            *helpCapture = text;
        else
            printOut(text.trimmed());
        return kOk;
    }
    return -1;
}

// What a command must never write over: the project, its inputs, its frames.
ProtectedFiles protectedFilesOf(const ProjectStore &store, const QStringList &inputs)
{
    ProtectedFiles files{store.filePath(), inputs, {}};
    for (const Frame &f : store.frames())
        files.frames << store.absolutePath(f.path);
    return files;
}

// A project this command created and then put nothing into is removed again: a failed command
// must not leave an empty project behind that looks like a result.
void discardIfEmptyAndNew(ProjectStore &store, bool existedBefore)
{
    if (existedBefore || !store.isOpen() || store.frameCount() > 0)
        return;
    const QString file = store.filePath();
    store.close();
    for (const char *suffix : {"", "-wal", "-shm", "-journal"})
        QFile::remove(file + QLatin1String(suffix));
}

// Commands that only read take no write lock (the window may have the project open) and work in a
// read-only folder; a project of an older schema is opened for writing once to migrate it. A
// damaged file is refused as for writers.
bool openForReading(ProjectStore &store, const QString &file, QString *error)
{
    if (!store.open(file, ProjectStore::OpenMode::ReadOnly, error)) {
        if (!error->contains(QLatin1String("schema version")))
            return false;
        if (!store.open(file, ProjectStore::OpenMode::OpenExisting, error))
            return false;
    }
    QString problem;
    if (!store.quickCheck(&problem)) {
        *error = QStringLiteral("project %1 is damaged (SQLite reports: %2); it was not changed. "
                                "Restore a backup, or "
                                "recover what is readable with: sqlite3 %1 .recover")
                     .arg(store.filePath(), problem);
        store.close();
        return false;
    }
    return true;
}

void printSummary(const ProjectStore &store)
{
    const ProjectCounts c = store.counts();
    printOut(QStringLiteral("project:       %1").arg(store.filePath()));
    printOut(QStringLiteral("frames:        %1 (%2 annotated, %3 failed, %4 pending)")
                 .arg(c.frames)
                 .arg(c.done)
                 .arg(c.failed)
                 .arg(c.pending));
    printOut(QStringLiteral("labels:        %1").arg(c.labels));
    printOut(
        QStringLiteral("ignored:       %1 markers outside the whitelist").arg(c.ignoredMarkers));
    printOut(QStringLiteral("needs review:  %1 frames").arg(c.needsReview));
    printOut(QStringLiteral("sequences:     %1").arg(c.sequences));
}

void runJob(Job &job, const QString &label)
{
    auto progress = std::make_unique<ProgressPrinter>(label);
    QEventLoop loop;
    QObject::connect(&job, &Job::progress, &loop,
                     [&](int done, int total) { progress->update(done, total); });
    QObject::connect(&job, &Job::titleChanged, &loop, [&](const QString &title) {
        progress->finish();
        progress =
            std::make_unique<ProgressPrinter>(QStringLiteral("%1: %2").arg(label, title.toLower()));
    });
    QObject::connect(&job, &Job::finished, &loop, &QEventLoop::quit);
    QTimer interruptPoll;
    QObject::connect(&interruptPoll, &QTimer::timeout, &loop, [&] {
        if (interrupted.load())
            job.cancel();
    });
    interruptPoll.start(100);
    QTimer::singleShot(0, &job, &Job::start);
    loop.exec();
    progress->finish();
}

} // namespace markerlabel::cli
