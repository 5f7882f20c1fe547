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

QList<DuplicateFrame> DuplicateFinder::repeatedBagMessages(const QList<KnownFrame> &existing,
                                                           const QList<NewFrame> &frames)
{
    // By record time, not topic: a copy of a bag may name its topics anew.
    auto keyOf = [](const BagOrigin &bag) { return bag.timestampNs; };
    QHash<qint64, QStringList> byMessage; // record time -> the files stored for it
    for (const KnownFrame &f : existing)
        if (f.bag)
            byMessage[keyOf(*f.bag)] << f.absolutePath;
    QSet<QString> known;
    for (const KnownFrame &f : existing)
        known.insert(f.absolutePath);
    QHash<QString, QByteArray> hashes;
    auto hashOf = [&](const QString &path) {
        auto it = hashes.find(path);
        if (it == hashes.end())
            it = hashes.insert(path, contentHash(path));
        return *it;
    };
    QList<DuplicateFrame> repeated;
    for (const NewFrame &f : frames) {
        if (!f.bag || known.contains(f.absolutePath))
            continue; // a path already in the project is that frame
        QStringList &same = byMessage[keyOf(*f.bag)];
        QString original;
        for (const QString &other : std::as_const(same))
            if (other != f.absolutePath && !hashOf(f.absolutePath).isEmpty() &&
                hashOf(other) == hashOf(f.absolutePath)) {
                original = other;
                break;
            }
        if (original.isEmpty())
            same << f.absolutePath;
        else
            repeated.append({f.absolutePath, original});
    }
    return repeated;
}

QList<NewFrame> DuplicateFinder::withoutDuplicates(const QList<KnownFrame> &existingFrames,
                                                   const QList<NewFrame> &frames,
                                                   QStringList *notes)
{
    QStringList existing;
    for (const KnownFrame &f : existingFrames)
        existing << f.absolutePath;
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
    for (const DuplicateFrame &d : repeatedBagMessages(existingFrames, frames)) {
        dropped.insert(d.path);
        // Written by this import and repeating a stored frame: nothing refers to it.
        QFile::remove(d.path);
        if (notes)
            *notes << QStringLiteral("%1: the same bag message as %2; not imported again")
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
