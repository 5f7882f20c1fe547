#include "export/framecheck.h"

#include "files/contenthash.h"
#include "files/regularfile.h"
#include "media/imageheader.h"
#include "media/imageio.h"

#include <QFileInfo>

namespace markerlabel {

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
    if (then.known() && !(now.size == then.size && now.mtimeNs == then.mtimeNs) &&
        now.hash != then.hash)
        return QStringLiteral("image changed since it was annotated (%1 bytes then, %2 now): its "
                              "labels are for the old image; annotate the project again "
                              "(markerlabel-cli annotate --project FILE) to label it anew%3")
            .arg(then.size)
            .arg(now.size)
            .arg(frame.reviewState == ReviewState::Unreviewed
                     ? QString()
                     : QStringLiteral(", then review it again"));
    const ImageHeaderInfo header = readImageHeader(*bytes);
    if (!header.ok())
        return QStringLiteral("no longer an image MarkerLabel can read (%1)").arg(header.error);
    const QSize stored(frame.width, frame.height);
    if (header.size != stored && header.size.transposed() != stored)
        return QStringLiteral("image is %1x%2 now, but was annotated at %3x%4")
            .arg(header.size.width())
            .arg(header.size.height())
            .arg(frame.width)
            .arg(frame.height);
    return {};
}

} // namespace markerlabel
