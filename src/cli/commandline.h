#pragma once

// One command's options, read one way: --help, the options a command requires, numbers in a
// range and keywords, each refused with the same kind of message naming the option; the first
// problem found is the one said. Then the project the command works on, opened or refused.

#include "domain/keywords.h"

#include <QCommandLineParser>

#include <optional>

namespace markerlabel {
class ProjectStore;
}

namespace markerlabel::cli {

class CommandLine
{
public:
    CommandLine(const QString &command, const QList<QCommandLineOption> &options);

    // -1 to go on, or the exit code (help shown, options not understood).
    int parse(const QString &description, const QStringList &args);

    bool isSet(const QCommandLineOption &option) const { return m_parser.isSet(option); }
    QString value(const QCommandLineOption &option) const { return m_parser.value(option); }

    // Each read gives the value, or a neutral one and keeps the problem for usageError().
    void require(const QList<QCommandLineOption> &options);
    double number(const QCommandLineOption &option, double low, double high, bool lowIncluded);
    int integer(const QCommandLineOption &option, int low, int high);
    template<typename Enum>
    Enum keyword(const QCommandLineOption &option, const QString &alsoAccepted = {})
    {
        if (const std::optional<Enum> v = fromKeyword<Enum>(value(option)))
            return *v;
        fail(QStringLiteral("%1 takes %2%3")
                 .arg(name(option), keywordList<Enum>(),
                      alsoAccepted.isEmpty() ? QString() : QStringLiteral(", or ") + alsoAccepted));
        return Enum{};
    }
    // Keeps `problem` unless an earlier one is kept.
    void fail(const QString &problem);

    bool hasProblem() const { return !m_problem.isEmpty(); }
    int usageError() const;
    int usageError(const QString &problem) const;
    // "markerlabel-cli CMD: message" on stderr; returns the exit code for failed inputs.
    int inputsFailed(const QString &message) const;
    // The existing project `option` names, for writing; false after saying why.
    bool openProject(const QCommandLineOption &option, ProjectStore &store) const;

    static QString name(const QCommandLineOption &option);

private:
    QString m_command;
    QCommandLineParser m_parser;
    QString m_problem;
};

} // namespace markerlabel::cli
