#pragma once

// The pixels detection may work on at once, in the whole process. Detection needs about ten
// bytes per pixel of its frame; a camera frame takes a sliver of the budget, while frames as
// large as an image may be (kMaxImagePixels) are detected one at a time, however many workers
// run: memory is bounded by the budget, not by the number of cores. Any thread.

#include <QtGlobal>

#include <condition_variable>
#include <mutex>
#include <optional>

namespace markerlabel {

class PixelBudget
{
public:
    // Held while a frame is worked on; gives its share back when destroyed.
    class Lease
    {
    public:
        Lease(Lease &&other) noexcept;
        Lease(const Lease &) = delete;
        Lease &operator=(const Lease &) = delete;
        Lease &operator=(Lease &&) = delete;
        ~Lease();

    private:
        friend class PixelBudget;
        Lease(PixelBudget *budget, qint64 share);
        PixelBudget *m_budget;
        qint64 m_share;
    };

    explicit PixelBudget(qint64 capacity);
    // The process's budget: as many pixels as the largest image allowed.
    static PixelBudget &shared();

    qint64 capacity() const { return m_capacity; }
    // Waits until `pixels` fit (a frame larger than the whole budget takes all of it).
    Lease acquire(qint64 pixels);
    std::optional<Lease> tryAcquire(qint64 pixels);

private:
    qint64 shareOf(qint64 pixels) const;
    void release(qint64 share);

    const qint64 m_capacity;
    qint64 m_inUse = 0;
    std::mutex m_mutex;
    std::condition_variable m_freed;
};

} // namespace markerlabel
