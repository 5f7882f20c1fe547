#include "files/outputguard.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>

#include <sys/stat.h>

namespace markerlabel {

namespace {
// The path with every link resolved, also for a file that does not exist yet (its folder is).
QString resolved(const QString &path)
{
    const QFileInfo info(path);
    if (info.exists())
        return info.canonicalFilePath();
    const QString folder = QFileInfo(info.absolutePath()).canonicalFilePath();
    return folder.isEmpty() ? QDir::cleanPath(info.absoluteFilePath())
                            : folder + u'/' + info.fileName();
}

bool sameInode(const QString &a, const QString &b)
{
    struct stat sa {
    }, sb{};
    return ::stat(QFile::encodeName(a).constData(), &sa) == 0 &&
           ::stat(QFile::encodeName(b).constData(), &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}
} // namespace

bool OutputGuard::checkFile(const QString &output, const ProtectedFiles &files, QString *error)
{
    auto refuse = [&](const QString &what) {
        *error = QStringLiteral("refusing to write %1: it is %2").arg(output, what);
        return false;
    };
    const QFileInfo info(output);
    if (info.isDir())
        return refuse(QStringLiteral("a folder"));
    const QString target = resolved(output);
    const bool exists = info.exists();
    if (!files.project.isEmpty()) {
        const QString project = resolved(files.project);
        if (target == project || (exists && sameInode(output, files.project)))
            return refuse(QStringLiteral("the project %1 itself").arg(files.project));
        for (const char *suffix : {"-wal", "-shm", "-journal", ".lock"})
            if (target == project + QLatin1String(suffix) ||
                target == QDir::cleanPath(QFileInfo(files.project).absoluteFilePath()) +
                              QLatin1String(suffix))
                return refuse(
                    QStringLiteral("a file SQLite keeps beside the project %1").arg(files.project));
    }
    for (const QString &input : files.inputs)
        if (target == resolved(input) || (exists && sameInode(output, input)))
            return refuse(QStringLiteral("an input (%1)").arg(input));
    const QString name = QFileInfo(target).fileName();
    for (const QString &frame : files.frames) // resolving 100k paths costs; names first
        if (QFileInfo(frame).fileName() == name && target == resolved(frame))
            return refuse(QStringLiteral("a frame of the project (%1)").arg(frame));
    return true;
}

} // namespace markerlabel
