#include "files/filelock.h"

#include <QFile>

#include <cerrno>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace markerlabel {

FileLock::~FileLock()
{
    unlock();
}

void FileLock::unlock()
{
    if (m_fd >= 0)
        ::close(m_fd);
    m_fd = -1;
}

FileLock::Result FileLock::lock(const QString &path, int openFlags, int operation)
{
    unlock();
    m_errno = 0;
    const QByteArray name = QFile::encodeName(path);
    struct stat before {};
    const bool existed = ::stat(name.constData(), &before) == 0;
    m_fd = ::open(name.constData(), openFlags | O_CLOEXEC | O_NONBLOCK, 0666);
    if (m_fd < 0) {
        m_errno = errno;
        return Result::CannotOpen;
    }
    struct stat st {};
    if (::fstat(m_fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        m_errno = EINVAL;
        unlock();
        return Result::CannotOpen;
    }
    m_created = !existed;
    if (::flock(m_fd, operation | LOCK_NB) != 0) {
        m_errno = errno;
        unlock();
        return Result::Busy;
    }
    return Result::Locked;
}

FileLock::Result FileLock::lockExclusive(const QString &path, bool create)
{
    return lock(path, O_RDWR | (create ? O_CREAT : 0), LOCK_EX);
}

FileLock::Result FileLock::lockShared(const QString &path)
{
    return lock(path, O_RDONLY, LOCK_SH);
}

} // namespace markerlabel
