#pragma once

#include "domain/types.h"

#include <QByteArray>
#include <QString>

#include <optional>

class QFile;

// Reading files that come from outside (images, bags, models, datasets) and writing the files
// MarkerLabel makes, with errors in words. Any thread.
namespace markerlabel {

// Why `path` cannot be read as a regular file, checked by name without opening it (links are
// followed); empty when it can. For libraries that open by name (SQLite, video decoders).
QString notRegularFileReason(const QString &path);

// Opens `path` for reading only if it is a regular file. The descriptor is opened non-blocking
// (opening a FIFO would otherwise wait for a writer) and checked with fstat before a byte is
// read, so a FIFO, device or socket is refused even if it took a file's place after a check by
// name. `error` gets the reason alone (the caller names the file).
bool openRegularFile(const QString &path, QFile &file, QString *error);
// The whole of a regular file of at most `maxBytes`; `identity`, when given, gets its size and
// modification time as read (fstat of the open file) and the content hash of the bytes.
std::optional<QByteArray> readRegularFile(const QString &path, qint64 maxBytes, QString *error,
                                          FileIdentity *identity = nullptr);
// Size and modification time by name (no hash); nothing if it is no regular file.
std::optional<FileIdentity> statIdentity(const QString &path);

// strerror's words, with what they mean for the common failures of a write.
QString systemErrorText(int code);

// Makes `folder` and its missing parents; `error` says why not, in words.
bool makeFolders(const QString &folder, QString *error);
// Writes all `size` bytes to `fd`, across short writes and interrupted calls.
bool writeAll(int fd, const char *data, qint64 size);
// Removes from `folder` (not below it) the temporaries writeFileWhole makes beside a file
// (".NAME.xxxxxx"), which only a writer killed mid-write leaves behind; for folders only
// MarkerLabel writes in, under the project's lock. Returns how many it removed.
int removeStaleTemporaries(const QString &folder);

// Writes `bytes` to `path` (whose folder must exist) whole or not at all: a new temporary beside
// it, synced, renamed into place. `error` names the path and says why in words ("the disk is full",
// "the file name ... is 261 bytes, more than the 255 a name may have").
bool writeFileWhole(const QString &path, const QByteArray &bytes, QString *error);

// The longest prefix of `name` whose UTF-8 encoding fits in `maxBytes` (no character cut).
QString fitToBytes(const QString &name, int maxBytes);

} // namespace markerlabel
