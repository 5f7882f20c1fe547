#include "media/pixelbudget.h"

#include "media/imageio.h"

#include <algorithm>

namespace markerlabel {

PixelBudget::Lease::Lease(PixelBudget *budget, qint64 share)
    : m_budget(budget)
    , m_share(share)
{}

PixelBudget::Lease::Lease(Lease &&other) noexcept
    : m_budget(other.m_budget)
    , m_share(other.m_share)
{
    other.m_budget = nullptr;
}

PixelBudget::Lease::~Lease()
{
    if (m_budget)
        m_budget->release(m_share);
}

PixelBudget::PixelBudget(qint64 capacity)
    : m_capacity(std::max<qint64>(1, capacity))
{}

PixelBudget &PixelBudget::shared()
{
    static PixelBudget budget(kMaxImagePixels);
    return budget;
}

qint64 PixelBudget::shareOf(qint64 pixels) const
{
    return std::clamp<qint64>(pixels, 1, m_capacity);
}

PixelBudget::Lease PixelBudget::acquire(qint64 pixels)
{
    const qint64 share = shareOf(pixels);
    std::unique_lock lock(m_mutex);
    m_freed.wait(lock, [&] { return m_inUse + share <= m_capacity; });
    m_inUse += share;
    return Lease(this, share);
}

std::optional<PixelBudget::Lease> PixelBudget::tryAcquire(qint64 pixels)
{
    const qint64 share = shareOf(pixels);
    std::lock_guard lock(m_mutex);
    if (m_inUse + share > m_capacity)
        return std::nullopt;
    m_inUse += share;
    return Lease(this, share);
}

void PixelBudget::release(qint64 share)
{
    {
        std::lock_guard lock(m_mutex);
        m_inUse -= share;
    }
    m_freed.notify_all();
}

} // namespace markerlabel
