#pragma once

#include <QString>
#include <QStringList>

namespace markerlabel {

// The files a command reads and must never write to: the project (and SQLite's files beside it),
// the inputs, and the project's frames.
struct ProtectedFiles {
    QString project;    // the project file as given
    QStringList inputs; // files and folders the command reads
    QStringList frames; // absolute paths of the project's images
};

// Checks an output file path before anything is written to it. An output that is a protected file
// under any name (the same spelling, a symbolic link to it, a hard link of it, the project's -wal,
// -shm or -journal) is refused with a message that says what it would have overwritten.
class OutputGuard
{
public:
    static bool checkFile(const QString &output, const ProtectedFiles &protectedFiles,
                          QString *error);
};

} // namespace markerlabel
