#include "files/contenthash.h"

#include "files/regularfile.h"

#include <QCryptographicHash>
#include <QFile>

#include <xxhash.h>

#include <memory>

namespace markerlabel {

namespace {
QByteArray hex(const XXH128_hash_t &h)
{
    XXH128_canonical_t canonical;
    XXH128_canonicalFromHash(&canonical, h);
    return QByteArray(reinterpret_cast<const char *>(canonical.digest), sizeof(canonical.digest))
        .toHex();
}
} // namespace

QByteArray contentHash(QByteArrayView bytes)
{
    return hex(XXH3_128bits(bytes.data(), size_t(bytes.size())));
}

std::optional<QByteArray> fileContentHash(const QString &path, QString *error)
{
    QFile file;
    if (!openRegularFile(path, file, error))
        return std::nullopt;
    std::unique_ptr<XXH3_state_t, decltype(&XXH3_freeState)> state(XXH3_createState(),
                                                                   XXH3_freeState);
    XXH3_128bits_reset(state.get());
    QByteArray block(1 << 20, Qt::Uninitialized);
    qint64 n = 0;
    while ((n = file.read(block.data(), block.size())) > 0)
        XXH3_128bits_update(state.get(), block.constData(), size_t(n));
    if (n < 0) {
        *error = file.errorString();
        return std::nullopt;
    }
    return hex(XXH3_128bits_digest(state.get()));
}

std::optional<QByteArray> fileSha256(const QString &path, QString *error)
{
    QFile file;
    if (!openRegularFile(path, file, error))
        return std::nullopt;
    QCryptographicHash hash(QCryptographicHash::Sha256);
    if (!hash.addData(&file)) {
        *error = file.errorString();
        return std::nullopt;
    }
    return hash.result().toHex();
}

std::optional<QByteArray> recordingIdentity(const QStringList &files, QString *error)
{
    if (files.isEmpty()) {
        *error = QStringLiteral("no file");
        return std::nullopt;
    }
    QFile file;
    if (!openRegularFile(files.first(), file, error))
        return std::nullopt;
    const QByteArray head = file.read(kHeadBytes);
    if (file.error() != QFileDevice::NoError) {
        *error = file.errorString();
        return std::nullopt;
    }
    return contentHash(head);
}

} // namespace markerlabel
