#pragma once

#include <QByteArray>
#include <QByteArrayView>
#include <QString>
#include <QStringList>

#include <optional>

// Content identities: what tells two files, recordings or models apart by their bytes.
// XXH3-128 where speed matters (every frame is hashed as it is annotated); SHA-256 where a file
// names a model. Any thread.
namespace markerlabel {

// 32 hex digits.
QByteArray contentHash(QByteArrayView bytes);
// The same of a regular file's whole content, streamed.
std::optional<QByteArray> fileContentHash(const QString &path, QString *error);
// 64 hex digits of SHA-256 (models: assist's and the sweep's caches).
std::optional<QByteArray> fileSha256(const QString &path, QString *error);

// A recording's identity (a bag's storage files, a video): the content hash of the first
// `kHeadBytes` of its first file. Copies and links of a recording share it, a new recording
// saved under the same name does not (its first chunk holds other images), and a bag that grew
// while it was recorded keeps it (its frames already imported are checked by their bytes).
inline constexpr qint64 kHeadBytes = 1 << 20;
std::optional<QByteArray> recordingIdentity(const QStringList &files, QString *error);

} // namespace markerlabel
