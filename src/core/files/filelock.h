#pragma once

#include <QString>

namespace markerlabel {

// An advisory lock on a file's identity (its inode), not on its name: the same file reached through
// a hard link or a symbolic link is the same lock. flock() locks are released by the kernel when
// the process dies, so no stale lock file is ever left behind. They do not interact with the POSIX
// locks SQLite takes on the same file. Keep the object alive for as long as the lock is needed,
// and (as for every descriptor on an SQLite file) until the SQLite connection is closed.
// Threading: any thread; one owner.
class FileLock
{
public:
    enum class Result { Locked, Busy, CannotOpen };

    FileLock() = default;
    ~FileLock();
    FileLock(const FileLock &) = delete;
    FileLock &operator=(const FileLock &) = delete;

    // Exclusive opens the file for writing (creating it when `create`), shared for reading.
    Result lockExclusive(const QString &path, bool create);
    Result lockShared(const QString &path);
    void unlock();
    bool created() const { return m_created; } // the file did not exist before lockExclusive
    int errorCode() const { return m_errno; }  // errno of the failed open

private:
    Result lock(const QString &path, int openFlags, int operation);
    int m_fd = -1;
    int m_errno = 0;
    bool m_created = false;
};

} // namespace markerlabel
