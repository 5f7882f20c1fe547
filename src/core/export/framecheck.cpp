#include "export/framecheck.h"

#include "files/contenthash.h"
#include "files/regularfile.h"
#include "media/imageheader.h"
#include "media/imageio.h"

#include <QFileInfo>

namespace markerlabel {

bool imageChangedSince(const Frame &frame, const QString &absolutePath)
{
    if (!frame.file.known())
        return false; // annotated before identities were recorded: nothing to compare
    const std::optional<FileIdentity> now = statIdentity(absolutePath);
    if (!now || now->size != frame.file.size)
        return true;
    // Size and time alone do not tell: a copy with -p, rsync -a or tar keeps the time, and raw
    // formats keep the size. The content decides (XXH3, a fraction of the decode it precedes).
    QString ignored;
    return fileContentHash(absolutePath, &ignored) != frame.file.hash;
}

QString imageNoLongerMatches(const Frame &frame, const QString &absolutePath)
{
    const QFileInfo info(absolutePath);
    if (!info.exists())
        return QStringLiteral("image file is gone (moved or deleted since it was annotated)");
    QString problem;
    FileIdentity now;
    const std::optional<QByteArray> bytes =
        readRegularFile(absolutePath, kMaxImageFileBytes, &problem, &now);
    if (!bytes)
        return problem;
    if (bytes->isEmpty())
        return QStringLiteral("image file is empty");
    const FileIdentity &then = frame.file;
    if (then.known() && now.hash != then.hash)
        return QStringLiteral("image changed since it was annotated (%1): its "
                              "labels are for the old image; annotate the project again "
                              "(markerlabel-cli annotate --project FILE) to label it anew%2")
            .arg(now.size == then.size
                     ? QStringLiteral("same size, other content")
                     : QStringLiteral("%1 bytes then, %2 now").arg(then.size).arg(now.size))
            .arg(frame.reviewState == ReviewState::Unreviewed
                     ? QString()
                     : QStringLiteral(", then review it again"));
    const ImageHeaderInfo header = readImageHeader(*bytes);
    if (!header.ok())
        return QStringLiteral("no longer an image MarkerLabel can read (%1)").arg(header.error);
    // As annotated: EXIF orientation applied, as detection saw it.
    const QSize shown = orientedSize(*bytes, header.size);
    if (shown != QSize(frame.width, frame.height))
        return QStringLiteral("image is %1x%2 now, but was annotated at %3x%4")
            .arg(shown.width())
            .arg(shown.height())
            .arg(frame.width)
            .arg(frame.height);
    return {};
}

} // namespace markerlabel
