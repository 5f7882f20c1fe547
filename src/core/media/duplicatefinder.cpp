#include "media/duplicatefinder.h"

#include <QCryptographicHash>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QSet>

namespace markerlabel {

namespace {
QByteArray contentHash(const QString &path)
{
    QFile file(path);
    if (!QFileInfo(path).isFile() || !file.open(QIODevice::ReadOnly))
        return {};
    QCryptographicHash hash(QCryptographicHash::Sha1);
    if (!hash.addData(&file))
        return {};
    return hash.result();
}
} // namespace

QList<DuplicateFrame> DuplicateFinder::find(const QStringList &existing,
                                            const QStringList &candidates)
{
    QHash<qint64, QStringList> bySize; // size -> files seen so far
    auto sizeOf = [](const QString &path) {
        const QFileInfo info(path);
        return info.isFile() ? info.size() : -1;
    };
    for (const QString &path : existing)
        if (const qint64 size = sizeOf(path); size > 0)
            bySize[size] << path;
    QHash<QString, QByteArray> hashes; // computed once per file, only for colliding sizes
    auto hashOf = [&](const QString &path) {
        auto it = hashes.find(path);
        if (it == hashes.end())
            it = hashes.insert(path, contentHash(path));
        return *it;
    };
    QList<DuplicateFrame> duplicates;
    for (const QString &path : candidates) {
        const qint64 size = sizeOf(path);
        if (size <= 0)
            continue;
        QStringList &same = bySize[size];
        const QByteArray mine = same.isEmpty() ? QByteArray() : hashOf(path);
        QString original;
        for (const QString &other : std::as_const(same))
            if (!mine.isEmpty() && hashOf(other) == mine) {
                original = other;
                break;
            }
        if (original.isEmpty())
            same << path;
        else
            duplicates.append({path, original});
    }
    return duplicates;
}

QList<NewFrame> DuplicateFinder::withoutDuplicates(const QStringList &existing,
                                                   const QList<NewFrame> &frames,
                                                   QStringList *notes)
{
    const QSet<QString> known(existing.cbegin(), existing.cend());
    QStringList stills;
    for (const NewFrame &f : frames)
        if (!f.groupKey.startsWith(QLatin1String("video:")) &&
            !f.groupKey.startsWith(QLatin1String("bag:")) && !known.contains(f.absolutePath))
            stills << f.absolutePath; // a path already in the project is that frame, not a copy
    QSet<QString> dropped;
    for (const DuplicateFrame &d : find(existing, stills)) {
        dropped.insert(d.path);
        if (notes)
            *notes << QStringLiteral("%1: the same image as %2; not imported again")
                          .arg(d.path, d.original);
    }
    if (dropped.isEmpty())
        return frames;
    QList<NewFrame> kept;
    for (const NewFrame &f : frames)
        if (!dropped.contains(f.absolutePath))
            kept << f;
    return kept;
}

} // namespace markerlabel
