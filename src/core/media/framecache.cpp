#include "media/framecache.h"

#include "media/imageio.h"

#include <QtConcurrent/QtConcurrentRun>

namespace markerlabel {

FrameCache::FrameCache(int capacity)
    : m_capacity(std::max(2, capacity))
{
    m_pool.setMaxThreadCount(2);
}

FrameCache::~FrameCache()
{
    m_pool.clear();
    m_pool.waitForDone();
}

bool FrameCache::contains(const QString &path) const
{
    return m_entries.contains(path);
}

void FrameCache::clear()
{
    m_pool.clear();
    m_pool.waitForDone();
    m_pending.clear();
    m_entries.clear();
    m_order.clear();
}

void FrameCache::remember(const QString &path, const Entry &entry)
{
    m_entries.insert(path, entry);
    m_order.removeOne(path);
    m_order.append(path);
    while (m_order.size() > m_capacity)
        m_entries.remove(m_order.takeFirst());
}

QImage FrameCache::image(const QString &path, QString *error)
{
    Entry entry;
    if (auto it = m_entries.constFind(path); it != m_entries.cend()) {
        entry = *it;
    } else if (auto pending = m_pending.find(path); pending != m_pending.end()) {
        entry = pending->result(); // waits for the prefetch rather than decoding twice
        m_pending.erase(pending);
    } else {
        entry.image = loadDisplayImage(path, &entry.error);
    }
    remember(path, entry);
    if (error)
        *error = entry.error;
    return entry.image;
}

void FrameCache::prefetch(const QStringList &paths)
{
    // Collect finished prefetches first, so the cache holds them.
    for (auto it = m_pending.begin(); it != m_pending.end();) {
        if (it->isFinished()) {
            remember(it.key(), it->result());
            it = m_pending.erase(it);
        } else {
            ++it;
        }
    }
    for (const QString &path : paths) {
        if (m_entries.contains(path) || m_pending.contains(path))
            continue;
        m_pending.insert(path, QtConcurrent::run(&m_pool, [path] {
                             Entry e;
                             e.image = loadDisplayImage(path, &e.error);
                             return e;
                         }));
    }
}

} // namespace markerlabel
