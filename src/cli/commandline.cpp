#include "commandline.h"

#include "clicommon.h"

#include "project/projectstore.h"

#include <limits>

namespace markerlabel::cli {

CommandLine::CommandLine(const QString &command, const QList<QCommandLineOption> &options)
    : m_command(command)
{
    for (const QCommandLineOption &o : options)
        m_parser.addOption(o);
}

int CommandLine::parse(const QString &description, const QStringList &args)
{
    return cli::parse(m_parser, m_command, description, args);
}

QString CommandLine::name(const QCommandLineOption &option)
{
    return QStringLiteral("--") + option.names().constLast();
}

void CommandLine::fail(const QString &problem)
{
    if (m_problem.isEmpty())
        m_problem = problem;
}

void CommandLine::require(const QList<QCommandLineOption> &options)
{
    QStringList spelled;
    bool missing = false;
    for (const QCommandLineOption &o : options) {
        spelled << name(o) + u' ' + o.valueName();
        missing = missing || !isSet(o);
    }
    if (!missing)
        return;
    const QString last = spelled.takeLast();
    fail(spelled.isEmpty() ? QStringLiteral("%1 is required").arg(last)
                           : QStringLiteral("%1 and %2 are required")
                                 .arg(spelled.join(QStringLiteral(", ")), last));
}

double CommandLine::number(const QCommandLineOption &option, double low, double high,
                           bool lowIncluded)
{
    bool ok = false;
    const double v = value(option).toDouble(&ok);
    if (ok && (lowIncluded ? v >= low : v > low) && v <= high)
        return v;
    fail(QStringLiteral("%1 takes a number %2 %3 and at most %4")
             .arg(name(option),
                  lowIncluded ? QStringLiteral("of at least") : QStringLiteral("above"))
             .arg(low)
             .arg(high));
    return low;
}

int CommandLine::integer(const QCommandLineOption &option, int low, int high)
{
    bool ok = false;
    const int v = value(option).toInt(&ok);
    if (ok && v >= low && v <= high)
        return v;
    fail(high == std::numeric_limits<int>::max()
             ? QStringLiteral("%1 takes a whole number of at least %2").arg(name(option)).arg(low)
             : QStringLiteral("%1 takes a whole number from %2 to %3")
                   .arg(name(option))
                   .arg(low)
                   .arg(high));
    return low;
}

int CommandLine::usageError() const
{
    return usageError(m_problem);
}

int CommandLine::usageError(const QString &problem) const
{
    return cli::usageError(m_command, problem);
}

int CommandLine::inputsFailed(const QString &message) const
{
    printErr(QStringLiteral("markerlabel-cli %1: %2").arg(m_command, message));
    return kInputsFailed;
}

bool CommandLine::openProject(const QCommandLineOption &option, ProjectStore &store) const
{
    QString error;
    if (store.open(value(option), ProjectStore::OpenMode::OpenExisting, &error))
        return true;
    inputsFailed(error);
    return false;
}

} // namespace markerlabel::cli
