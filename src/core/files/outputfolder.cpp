#include "files/outputfolder.h"

#include "files/regularfile.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRandomGenerator>

#include <cerrno>
#include <cstring>

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace markerlabel {

namespace {
QString systemError(int code)
{
    return QString::fromLocal8Bit(std::strerror(code));
}

QByteArray encoded(const QString &name)
{
    return QFile::encodeName(name);
}

qint64 nanoseconds(const timespec &t)
{
    return qint64(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

EntryStat fromStat(const struct stat &st)
{
    EntryStat s;
    s.exists = true;
    s.regular = S_ISREG(st.st_mode);
    s.symlink = S_ISLNK(st.st_mode);
    s.directory = S_ISDIR(st.st_mode);
    s.device = quint64(st.st_dev);
    s.inode = quint64(st.st_ino);
    s.size = qint64(st.st_size);
    s.mtimeNs = nanoseconds(st.st_mtim);
    s.ctimeNs = nanoseconds(st.st_ctim);
    return s;
}
} // namespace

OutputFolder::~OutputFolder()
{
    closeAll();
}

void OutputFolder::closeAll()
{
    for (int fd : std::as_const(m_folders))
        ::close(fd);
    m_folders.clear();
    if (m_root >= 0)
        ::close(m_root); // releases the lock
    m_root = -1;
}

bool OutputFolder::isCleanRelative(const QString &relative)
{
    if (relative.isEmpty() || relative.startsWith(u'/') || relative.contains(u'\\') ||
        relative.contains(QChar(0)))
        return false;
    for (const QString &part : relative.split(u'/'))
        if (part.isEmpty() || part == QLatin1String(".") || part == QLatin1String(".."))
            return false;
    return true;
}

bool OutputFolder::open(const QString &path, QString *error)
{
    closeAll();
    m_path = QDir::cleanPath(QFileInfo(path).absoluteFilePath());
    const QFileInfo info(m_path);
    if (info.isSymLink()) {
        *error = QStringLiteral("%1 is a symbolic link; give the folder it points to (MarkerLabel "
                                "never writes through links)")
                     .arg(m_path);
        return false;
    }
    if (info.exists() && !info.isDir()) {
        *error = QStringLiteral("%1 exists and is not a folder").arg(m_path);
        return false;
    }
    if (!info.exists() && !makeFolders(m_path, error))
        return false;
    m_root = ::open(encoded(m_path).constData(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (m_root < 0) {
        *error = QStringLiteral("cannot open folder %1: %2").arg(m_path, systemError(errno));
        return false;
    }
    if (::flock(m_root, LOCK_EX | LOCK_NB) != 0) {
        const int code = errno;
        closeAll();
        *error =
            code == EWOULDBLOCK
                ? QStringLiteral(
                      "another MarkerLabel export is writing into %1; wait until it has finished")
                      .arg(m_path)
                : QStringLiteral("cannot lock folder %1: %2").arg(m_path, systemError(code));
        return false;
    }
    m_canonical = QFileInfo(m_path).canonicalFilePath();
    return true;
}

int OutputFolder::openFolder(const QString &relativeDir, bool create, QString *error) const
{
    if (relativeDir.isEmpty())
        return m_root;
    if (const auto it = m_folders.constFind(relativeDir); it != m_folders.cend())
        return *it;
    if (!isCleanRelative(relativeDir)) {
        if (error)
            *error = QStringLiteral("refusing the path %1 inside %2").arg(relativeDir, m_path);
        return -1;
    }
    const qsizetype slash = relativeDir.lastIndexOf(u'/');
    const int parent = slash < 0 ? m_root : openFolder(relativeDir.left(slash), create, error);
    if (parent < 0)
        return -1;
    const QByteArray name = encoded(relativeDir.mid(slash + 1));
    int fd = ::openat(parent, name.constData(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0 && errno == ENOENT && create) {
        if (::mkdirat(parent, name.constData(), 0777) != 0 && errno != EEXIST) {
            if (error)
                *error = QStringLiteral("cannot create folder %1: %2")
                             .arg(filePath(relativeDir), systemError(errno));
            return -1;
        }
        fd = ::openat(parent, name.constData(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    }
    if (fd < 0) {
        if (error)
            *error = errno == ELOOP || errno == ENOTDIR
                         ? QStringLiteral("%1 is a symbolic link or not a folder; MarkerLabel "
                                          "never writes through links")
                               .arg(filePath(relativeDir))
                         : QStringLiteral("cannot open folder %1: %2")
                               .arg(filePath(relativeDir), systemError(errno));
        return -1;
    }
    m_folders.insert(relativeDir, fd);
    return fd;
}

int OutputFolder::parentOf(const QString &relative, bool create, QString *name,
                           QString *error) const
{
    if (!isCleanRelative(relative)) {
        if (error)
            *error = QStringLiteral("refusing the path %1 inside %2").arg(relative, m_path);
        return -1;
    }
    const qsizetype slash = relative.lastIndexOf(u'/');
    *name = relative.mid(slash + 1);
    return openFolder(slash < 0 ? QString() : relative.left(slash), create, error);
}

EntryStat OutputFolder::stat(const QString &relative) const
{
    QString name;
    const int dir = parentOf(relative, false, &name, nullptr);
    struct stat st {};
    if (dir < 0 || ::fstatat(dir, encoded(name).constData(), &st, AT_SYMLINK_NOFOLLOW) != 0)
        return {};
    return fromStat(st);
}

QStringList OutputFolder::entries(const QString &relativeDir) const
{
    const int dir = openFolder(relativeDir, false, nullptr);
    if (dir < 0)
        return {};
    const int copy =
        ::openat(dir, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC); // fdopendir takes the descriptor
    DIR *listing = copy >= 0 ? ::fdopendir(copy) : nullptr;
    if (!listing) {
        if (copy >= 0)
            ::close(copy);
        return {};
    }
    QStringList names;
    while (const dirent *entry = ::readdir(listing)) {
        const QString name = QFile::decodeName(entry->d_name);
        if (name != QLatin1String(".") && name != QLatin1String(".."))
            names << name;
    }
    ::closedir(listing);
    names.sort();
    return names;
}

std::optional<QByteArray> OutputFolder::readFile(const QString &relative, qint64 maxBytes,
                                                 QString *error) const
{
    QString name;
    const int dir = parentOf(relative, false, &name, error);
    if (dir < 0)
        return std::nullopt;
    const int fd =
        ::openat(dir, encoded(name).constData(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        *error =
            errno == ELOOP
                ? QStringLiteral("%1 is a symbolic link; MarkerLabel does not follow it")
                      .arg(filePath(relative))
                : QStringLiteral("cannot read %1: %2").arg(filePath(relative), systemError(errno));
        return std::nullopt;
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size > maxBytes) {
        ::close(fd);
        *error =
            S_ISREG(st.st_mode)
                ? QStringLiteral("%1 is larger than %2 bytes").arg(filePath(relative)).arg(maxBytes)
                : QStringLiteral("%1 is not a regular file").arg(filePath(relative));
        return std::nullopt;
    }
    QByteArray bytes(qsizetype(st.st_size), Qt::Uninitialized);
    qint64 got = 0;
    while (got < bytes.size()) {
        const ssize_t n = ::read(fd, bytes.data() + got, size_t(bytes.size() - got));
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        got += n;
    }
    ::close(fd);
    bytes.resize(qsizetype(got));
    return bytes;
}

bool OutputFolder::createFile(const QString &relative, const QByteArray &bytes, QString *error)
{
    QString name;
    const int dir = parentOf(relative, true, &name, error);
    if (dir < 0)
        return false;
    const QByteArray leaf = encoded(name);
    const int fd =
        ::openat(dir, leaf.constData(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
        *error =
            errno == EEXIST
                ? QStringLiteral("%1 already exists; an export never overwrites a file")
                      .arg(filePath(relative))
                : QStringLiteral("cannot write %1: %2").arg(filePath(relative), systemError(errno));
        return false;
    }
    const bool ok = writeAll(fd, bytes.constData(), bytes.size());
    const int code = errno;
    if (::close(fd) != 0 || !ok) {
        ::unlinkat(dir, leaf.constData(), 0); // ours, just made: no half file stays
        *error = QStringLiteral("cannot write %1: %2")
                     .arg(filePath(relative), systemError(ok ? errno : code));
        return false;
    }
    return true;
}

bool OutputFolder::copyFile(const QString &source, const QString &relative, QString *error)
{
    const int in = ::open(encoded(source).constData(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    struct stat st {};
    if (in < 0 || ::fstat(in, &st) != 0 || !S_ISREG(st.st_mode)) {
        const int code = errno;
        if (in >= 0)
            ::close(in);
        *error = in >= 0 ? QStringLiteral("%1 is not a regular file").arg(source)
                         : QStringLiteral("cannot read %1: %2").arg(source, systemError(code));
        return false;
    }
    QString name;
    const int dir = parentOf(relative, true, &name, error);
    const QByteArray leaf = encoded(name);
    const int out = dir < 0 ? -1
                            : ::openat(dir, leaf.constData(),
                                       O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (out < 0) {
        if (dir >= 0)
            *error = errno == EEXIST
                         ? QStringLiteral("%1 already exists; an export never overwrites a file")
                               .arg(filePath(relative))
                         : QStringLiteral("cannot write %1: %2")
                               .arg(filePath(relative), systemError(errno));
        ::close(in);
        return false;
    }
    bool ok = true;
    bool shrank = false; // the source got shorter while it was copied: the copy is refused
    qint64 left = qint64(st.st_size);
    bool kernelCopy = true;
    while (ok && left > 0) {
        ssize_t n = kernelCopy ? ::copy_file_range(in, nullptr, out, nullptr, size_t(left), 0) : -1;
        if (n < 0 && kernelCopy &&
            (errno == EXDEV || errno == ENOSYS || errno == EINVAL || errno == EOPNOTSUPP)) {
            kernelCopy = false; // another file system or an old kernel: plain reads and writes
            continue;
        }
        if (!kernelCopy) {
            char buffer[1 << 16];
            n = ::read(in, buffer, sizeof buffer);
            if (n > 0 && !writeAll(out, buffer, n))
                n = -1;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n == 0)
            shrank = true;
        if (n <= 0) {
            ok = false;
            break;
        }
        left -= n;
    }
    const int code = errno;
    ::close(in);
    if (::close(out) != 0 || !ok) {
        ::unlinkat(dir, leaf.constData(), 0);
        *error = QStringLiteral("cannot copy %1 to %2: %3")
                     .arg(source, filePath(relative),
                          shrank ? QStringLiteral("the file shrank while it was copied")
                                 : systemError(code));
        return false;
    }
    return true;
}

bool OutputFolder::hardlinkFile(const QString &source, const QString &relative, QString *error)
{
    QString name;
    const int dir = parentOf(relative, true, &name, error);
    if (dir < 0)
        return false;
    if (::linkat(AT_FDCWD, encoded(source).constData(), dir, encoded(name).constData(), 0) != 0) {
        *error = QStringLiteral("cannot link %1 to %2: %3")
                     .arg(source, filePath(relative), systemError(errno));
        return false;
    }
    return true;
}

bool OutputFolder::symlinkFile(const QString &target, const QString &relative, QString *error)
{
    QString name;
    const int dir = parentOf(relative, true, &name, error);
    if (dir < 0)
        return false;
    if (::symlinkat(encoded(target).constData(), dir, encoded(name).constData()) != 0) {
        *error = QStringLiteral("cannot make the link %1: %2")
                     .arg(filePath(relative), systemError(errno));
        return false;
    }
    return true;
}

bool OutputFolder::replaceFile(const QString &relative, const QByteArray &bytes, QString *error)
{
    QString name;
    const int dir = parentOf(relative, true, &name, error);
    if (dir < 0)
        return false;
    // name.XXXXXX, the pattern QSaveFile uses, so a kill mid-write leaves a name we recognise.
    static const char alphabet[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    QByteArray temporary;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        temporary = encoded(name) + '.';
        for (int i = 0; i < 6; ++i)
            temporary += alphabet[QRandomGenerator::global()->bounded(int(sizeof alphabet - 1))];
        fd = ::openat(dir, temporary.constData(),
                      O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0) {
        *error = QStringLiteral("cannot write %1: %2").arg(filePath(relative), systemError(errno));
        return false;
    }
    bool ok = writeAll(fd, bytes.constData(), bytes.size()) && ::fdatasync(fd) == 0;
    int code = errno;
    ok = ::close(fd) == 0 && ok;
    // rename replaces the entry itself: a link in its place is replaced, not followed.
    if (ok && ::renameat(dir, temporary.constData(), dir, encoded(name).constData()) != 0) {
        ok = false;
        code = errno;
    }
    if (!ok) {
        ::unlinkat(dir, temporary.constData(), 0);
        *error = QStringLiteral("cannot write %1: %2").arg(filePath(relative), systemError(code));
        return false;
    }
    ::fsync(dir); // the rename itself survives a crash
    return true;
}

bool OutputFolder::removeFile(const QString &relative, QString *error)
{
    QString name;
    const int dir = parentOf(relative, false, &name, error);
    if (dir < 0)
        return false;
    if (::unlinkat(dir, encoded(name).constData(), 0) != 0 && errno != ENOENT) {
        *error = QStringLiteral("cannot remove %1: %2").arg(filePath(relative), systemError(errno));
        return false;
    }
    return true;
}

bool OutputFolder::removeEmptyFolder(const QString &relative)
{
    QString name;
    const int dir = parentOf(relative, false, &name, nullptr);
    if (dir < 0)
        return false;
    // Descriptors of the folder and everything below it would keep pointing at the removed one.
    for (auto it = m_folders.begin(); it != m_folders.end();) {
        if (it.key() == relative || it.key().startsWith(relative + u'/')) {
            ::close(it.value());
            it = m_folders.erase(it);
        } else {
            ++it;
        }
    }
    return ::unlinkat(dir, encoded(name).constData(), AT_REMOVEDIR) == 0;
}

} // namespace markerlabel
