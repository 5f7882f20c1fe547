#include "files/regularfile.h"

#include "files/contenthash.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRandomGenerator>
#include <QRegularExpression>

#include <cerrno>
#include <climits>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace markerlabel {

namespace {
QString kindOf(mode_t mode)
{
    if (S_ISDIR(mode))
        return QStringLiteral("is a folder, not a file");
    if (S_ISFIFO(mode))
        return QStringLiteral("is a FIFO (named pipe), not a regular file; not read");
    if (S_ISSOCK(mode))
        return QStringLiteral("is a socket, not a regular file; not read");
    if (S_ISCHR(mode) || S_ISBLK(mode))
        return QStringLiteral("is a device, not a regular file; not read");
    return QStringLiteral("is not a regular file; not read");
}

// The part of `path` a name-too-long error is about: its longest component.
QString nameTooLong(const QString &path)
{
    QString longest;
    for (const QString &part : path.split(u'/', Qt::SkipEmptyParts))
        if (part.toUtf8().size() > longest.toUtf8().size())
            longest = part;
    const qsizetype bytes = QFile::encodeName(path).size();
    if (longest.toUtf8().size() > NAME_MAX)
        return QStringLiteral("the name %1 is %2 bytes, more than the %3 a file name may have")
            .arg(longest)
            .arg(longest.toUtf8().size())
            .arg(NAME_MAX);
    return QStringLiteral("the path is %1 bytes, more than the %2 a path may have")
        .arg(bytes)
        .arg(PATH_MAX);
}
} // namespace

bool writeAll(int fd, const char *data, qint64 size)
{
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size_t(size));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            return false;
        data += n;
        size -= n;
    }
    return true;
}

QString notRegularFileReason(const QString &path)
{
    struct stat st {};
    if (::stat(QFile::encodeName(path).constData(), &st) != 0)
        return errno == ENOENT ? QStringLiteral("does not exist") : systemErrorText(errno);
    return S_ISREG(st.st_mode) ? QString() : kindOf(st.st_mode);
}

bool openRegularFile(const QString &path, QFile &file, QString *error)
{
    const int fd =
        ::open(QFile::encodeName(path).constData(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        *error = errno == ENOENT ? QStringLiteral("does not exist") : systemErrorText(errno);
        return false;
    }
    struct stat st {};
    const bool stated = ::fstat(fd, &st) == 0;
    if (!stated || !S_ISREG(st.st_mode)) {
        *error = stated ? kindOf(st.st_mode) : systemErrorText(errno);
        ::close(fd);
        return false;
    }
    // Reads of a regular file never block; the flag is cleared so nothing downstream sees EAGAIN.
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    if (!file.open(fd, QIODevice::ReadOnly, QFileDevice::AutoCloseHandle)) {
        *error = file.errorString();
        ::close(fd);
        return false;
    }
    return true;
}

namespace {
qint64 nanoseconds(const timespec &t)
{
    return qint64(t.tv_sec) * 1000000000LL + t.tv_nsec;
}
} // namespace

std::optional<FileIdentity> statIdentity(const QString &path)
{
    struct stat st {};
    if (::stat(QFile::encodeName(path).constData(), &st) != 0 || !S_ISREG(st.st_mode))
        return std::nullopt;
    FileIdentity identity;
    identity.size = qint64(st.st_size);
    identity.mtimeNs = nanoseconds(st.st_mtim);
    return identity;
}

std::optional<QByteArray> readRegularFile(const QString &path, qint64 maxBytes, QString *error,
                                          FileIdentity *identity)
{
    QFile file;
    if (!openRegularFile(path, file, error))
        return std::nullopt;
    struct stat st {};
    if (identity && ::fstat(file.handle(), &st) == 0) {
        identity->size = qint64(st.st_size);
        identity->mtimeNs = nanoseconds(st.st_mtim);
    }
    const qint64 size = file.size();
    if (size > maxBytes) {
        *error =
            QStringLiteral("is %1 bytes, more than the %2 read for it").arg(size).arg(maxBytes);
        return std::nullopt;
    }
    // As many bytes as the file has, and one more to see it grow: a buffer of the limit would
    // cost its whole size wherever the allocator fills what it hands out.
    QByteArray bytes = file.read(size + 1);
    if (bytes.size() > size) {
        *error = QStringLiteral("grew while it was read (%1 bytes when it was opened)").arg(size);
        return std::nullopt;
    }
    if (file.error() != QFileDevice::NoError) {
        *error = file.errorString();
        return std::nullopt;
    }
    if (identity) {
        identity->size = bytes.size();
        identity->hash = contentHash(bytes);
    }
    return bytes;
}

QString systemErrorText(int code)
{
    const QString words = QString::fromLocal8Bit(std::strerror(code));
    switch (code) {
    case ENOSPC:
        return QStringLiteral("the disk is full (%1)").arg(words);
    case EDQUOT:
        return QStringLiteral("the disk quota is used up (%1)").arg(words);
    case EROFS:
        return QStringLiteral("the file system is read-only (%1)").arg(words);
    case EACCES:
    case EPERM:
        return QStringLiteral("no permission (%1)").arg(words);
    default:
        return words;
    }
}

bool makeFolders(const QString &folder, QString *error)
{
    if (QDir().mkpath(folder))
        return true;
    // mkpath says nothing of why: ask the first folder that is missing.
    QString missing = folder;
    while (!QFileInfo::exists(QFileInfo(missing).absolutePath()))
        missing = QFileInfo(missing).absolutePath();
    const int code = ::mkdir(QFile::encodeName(missing).constData(), 0777) == 0 ? EIO : errno;
    *error = QStringLiteral("cannot make folder %1: %2")
                 .arg(missing, code == ENAMETOOLONG ? nameTooLong(missing) : systemErrorText(code));
    return false;
}

bool writeFileWhole(const QString &path, const QByteArray &bytes, QString *error)
{
    auto failed = [&](int code) {
        *error = QStringLiteral("cannot write %1: %2")
                     .arg(path, code == ENAMETOOLONG ? nameTooLong(path) : systemErrorText(code));
        return false;
    };
    const QFileInfo info(path);
    if (info.fileName().toUtf8().size() > NAME_MAX)
        return failed(ENAMETOOLONG);
    // The temporary's name fits wherever the final one does: it is never longer than NAME_MAX.
    const QString stem = fitToBytes(info.fileName(), NAME_MAX - 14);
    const QString temporary =
        QStringLiteral("%1/.%2.%3")
            .arg(info.absolutePath(), stem)
            .arg(QRandomGenerator::global()->generate() & 0xFFFFFF, 6, 16, QChar(u'0'));
    const QByteArray tmp = QFile::encodeName(temporary);
    const int fd = ::open(tmp.constData(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0)
        return failed(errno);
    const bool written = writeAll(fd, bytes.constData(), bytes.size()) && ::fsync(fd) == 0;
    const int code = errno;
    if (::close(fd) != 0 || !written) {
        ::unlink(tmp.constData());
        return failed(written ? errno : code);
    }
    if (::rename(tmp.constData(), QFile::encodeName(path).constData()) != 0) {
        const int renameError = errno;
        ::unlink(tmp.constData());
        return failed(renameError);
    }
    return true;
}

int removeStaleTemporaries(const QString &folder)
{
    static const QRegularExpression temporary(QStringLiteral("^\\..+\\.[0-9a-f]{6}$"));
    int removed = 0;
    const QDir dir(folder);
    for (const QString &name : dir.entryList(QDir::Files | QDir::Hidden | QDir::System))
        if (temporary.match(name).hasMatch() && QFile::remove(dir.filePath(name)))
            ++removed;
    return removed;
}

QString fitToBytes(const QString &name, int maxBytes)
{
    if (name.toUtf8().size() <= maxBytes)
        return name;
    QString fitted;
    int bytes = 0;
    for (qsizetype i = 0; i < name.size();) {
        const qsizetype step = name.at(i).isHighSurrogate() && i + 1 < name.size() ? 2 : 1;
        const QString character = name.mid(i, step);
        const int size = int(character.toUtf8().size());
        if (bytes + size > maxBytes)
            break;
        fitted += character;
        bytes += size;
        i += step;
    }
    return fitted;
}

} // namespace markerlabel
