#pragma once

#include <QList>
#include <QString>

namespace markerlabel::cli {

struct CommandHelp {
    QString name;
    QString synopsis;
    QString help; // the command's --help text
};

// markerlabel-cli(1) in roff, from the commands' own --help texts.
QString manPageOf(const QList<CommandHelp> &commands, const QString &exitCodes);

} // namespace markerlabel::cli
