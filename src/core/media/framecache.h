#pragma once

#include <QFuture>
#include <QHash>
#include <QImage>
#include <QMutex>
#include <QStringList>
#include <QThreadPool>

namespace markerlabel {

// Decoded display images of recently shown and upcoming frames. prefetch() decodes in the
// background on a private pool, so stepping to the next frame usually finds it ready.
// Call from one thread (the GUI's); decoding happens on the pool.
class FrameCache
{
public:
    explicit FrameCache(int capacity = 12);
    ~FrameCache();

    // The image at `path`, from the cache, from a prefetch under way, or decoded now.
    QImage image(const QString &path, QString *error = nullptr);
    void prefetch(const QStringList &paths);
    bool contains(const QString &path) const;
    void clear();

private:
    struct Entry {
        QImage image;
        QString error;
    };
    void remember(const QString &path, const Entry &entry);

    int m_capacity;
    QThreadPool m_pool;
    QHash<QString, Entry> m_entries;
    QStringList m_order; // least recently used first
    QHash<QString, QFuture<Entry>> m_pending;
};

} // namespace markerlabel
