#pragma once

#include <QStringList>

namespace markerlabel {

// markerlabel-cli: subcommands over the core jobs. Needs a QCoreApplication.
// Exit codes: 0 all good, 1 some inputs failed, 2 usage error.
class CliApp
{
public:
    static int run(const QStringList &arguments);
};

} // namespace markerlabel
