#pragma once

#include <QByteArray>
#include <QHash>
#include <QString>
#include <QStringList>

#include <optional>

namespace markerlabel {

// What lstat says of one entry inside an OutputFolder (links are never followed).
struct EntryStat {
    bool exists = false;
    bool regular = false;
    bool symlink = false;
    bool directory = false;
    quint64 device = 0;
    quint64 inode = 0;
    qint64 size = 0;
    qint64 mtimeNs = 0;
    qint64 ctimeNs = 0;
};

// A folder that one process writes into, e.g. a dataset being exported. Every operation goes
// through directory descriptors opened with O_NOFOLLOW, so no write can leave the folder through a
// symbolic link, whichever part of the path is a link; files are only ever created new (O_EXCL),
// so nothing that exists is overwritten, except through replaceFile(), which the caller uses only
// for a file it knows it wrote. The folder is locked (flock on its descriptor) for the object's
// life: a second OutputFolder on the same folder, in any process and under any name, is refused.
// Paths are relative to the folder, '/'-separated, without "." or "..".
// Threading: one thread at a time.
class OutputFolder
{
public:
    OutputFolder() = default;
    ~OutputFolder();
    OutputFolder(const OutputFolder &) = delete;
    OutputFolder &operator=(const OutputFolder &) = delete;

    // Creates the folder (and missing parents) if needed and locks it. Refuses a path that is a
    // symbolic link, is not a folder, or is locked by another OutputFolder.
    bool open(const QString &path, QString *error);
    bool isOpen() const { return m_root >= 0; }
    QString path() const { return m_path; }               // absolute, cleaned
    QString canonicalPath() const { return m_canonical; } // with the parents' links resolved
    QString filePath(const QString &relative) const { return m_path + u'/' + relative; }

    EntryStat stat(const QString &relative) const;
    // Names in a sub-folder ("" = the folder itself); empty if it is missing or a link.
    QStringList entries(const QString &relativeDir = {}) const;
    // Reads a regular file of at most maxBytes; a link, a FIFO or a device is refused.
    std::optional<QByteArray> readFile(const QString &relative, qint64 maxBytes,
                                       QString *error) const;

    // Create a new entry; fail if anything is in its place. Missing folders are made.
    bool createFile(const QString &relative, const QByteArray &bytes, QString *error);
    bool copyFile(const QString &source, const QString &relative, QString *error);
    bool hardlinkFile(const QString &source, const QString &relative, QString *error);
    bool symlinkFile(const QString &target, const QString &relative, QString *error);
    // Writes a temporary beside `relative`, syncs it and renames it into place: whole or not at
    // all.
    bool replaceFile(const QString &relative, const QByteArray &bytes, QString *error);
    // Removes a file or link (never a folder, never what a link points to).
    bool removeFile(const QString &relative, QString *error);
    bool removeEmptyFolder(const QString &relative); // false if not empty or missing

    // A relative path this class accepts (no "..", no ".", not absolute, no empty parts).
    static bool isCleanRelative(const QString &relative);

private:
    int openFolder(const QString &relativeDir, bool create, QString *error) const;
    int parentOf(const QString &relative, bool create, QString *name, QString *error) const;
    void closeAll();

    int m_root = -1;
    QString m_path;
    QString m_canonical;
    mutable QHash<QString, int> m_folders; // sub-folder -> descriptor, opened once
};

} // namespace markerlabel
