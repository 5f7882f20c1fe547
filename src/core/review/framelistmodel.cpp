#include "review/framelistmodel.h"

#include "review/flagwords.h"

#include <QColor>

namespace markerlabel {

namespace {
constexpr int kPage = 128;       // rows fetched around a miss
constexpr int kMaxCached = 4096; // rows kept; past that the cache starts over
} // namespace

QColor FrameListModel::stateColour(ReviewState state, bool needsReview)
{
    // The canvas's palette (Okabe–Ito): reviewed is the accepted labels' teal.
    switch (state) {
    case ReviewState::Reviewed:
        return QColor(0x00, 0x99, 0x88);
    case ReviewState::Negative:
        return QColor(0x00, 0x72, 0xb2);
    case ReviewState::Excluded:
        return QColor(0x5a, 0x5a, 0x5a);
    case ReviewState::Unreviewed:
        break;
    }
    return needsReview ? QColor(0xd5, 0x5e, 0x00) : QColor(0xc8, 0xc8, 0xc8);
}

QList<FrameListModel::StateLook> FrameListModel::stateLooks()
{
    return {
        {tr("needs review"),
         tr("The detector found evidence of a missed or uncertain marker (J goes to the next)"),
         stateColour(ReviewState::Unreviewed, true)},
        {tr("unreviewed"), tr("Not looked at by a person yet"),
         stateColour(ReviewState::Unreviewed, false)},
        {tr("reviewed"), tr("A person accepted the frame's labels"),
         stateColour(ReviewState::Reviewed, false)},
        {tr("negative"), tr("A person said the frame holds no marker: a background image"),
         stateColour(ReviewState::Negative, false)},
        {tr("excluded"), tr("Left out of every export"), stateColour(ReviewState::Excluded, false)},
    };
}

FrameListModel::FrameListModel(QObject *parent)
    : QAbstractListModel(parent)
{}

void FrameListModel::setStore(const ProjectStore *store)
{
    m_store = store;
    refresh();
}

void FrameListModel::setFilter(FrameFilter filter)
{
    m_filter = filter;
    refresh();
}

void FrameListModel::setFrameSort(FrameSort sort)
{
    m_sort = sort;
    refresh();
}

void FrameListModel::refresh()
{
    beginResetModel();
    m_cache.clear();
    m_ids = m_store ? m_store->frameIds(m_filter, m_sort) : QList<qint64>();
    endResetModel();
}

void FrameListModel::refreshFrame(qint64 frameId)
{
    m_cache.remove(frameId);
    const int row = rowOf(frameId);
    if (row >= 0)
        emit dataChanged(index(row), index(row));
}

QList<int> FrameListModel::filterCounts() const
{
    return m_store ? m_store->filterCounts() : QList<int>(2 * kFrameFilterCount, 0);
}

int FrameListModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : int(m_ids.size());
}

int FrameListModel::rowOf(qint64 frameId) const
{
    return int(m_ids.indexOf(frameId));
}

const Frame *FrameListModel::cached(int row) const
{
    if (row < 0 || row >= m_ids.size() || !m_store)
        return nullptr;
    const qint64 id = m_ids[row];
    auto it = m_cache.constFind(id);
    if (it != m_cache.cend())
        return &*it;
    if (m_cache.size() > kMaxCached)
        m_cache.clear();
    const int first = std::max(0, row - kPage / 2);
    const int last = std::min(int(m_ids.size()), first + kPage);
    for (const Frame &f : m_store->framesByIds(m_ids.mid(first, last - first)))
        m_cache.insert(f.id, f);
    it = m_cache.constFind(id);
    return it != m_cache.cend() ? &*it : nullptr;
}

Frame FrameListModel::frameAt(int row) const
{
    const Frame *f = cached(row);
    return f ? *f : Frame();
}

QVariant FrameListModel::data(const QModelIndex &index, int role) const
{
    if (!index.isValid())
        return {};
    const Frame *f = cached(index.row());
    if (!f)
        return {};
    // One meaning everywhere (filter, counts, summary): flagged and not yet reviewed.
    const bool needsReview = f->flags.contains(QLatin1String(flag::NeedsReview)) &&
                             f->reviewState == ReviewState::Unreviewed;
    switch (role) {
    case Qt::DisplayRole:
        // A frame not annotated yet has no count: "(0)" would say the detector found nothing.
        return f->detectState == DetectState::Pending
                   ? QStringLiteral("%1  (…)").arg(f->displayName)
                   : QStringLiteral("%1  (%2)").arg(f->displayName).arg(f->labelCount);
    case Qt::ToolTipRole:
        if (f->detectState == DetectState::Pending)
            return tr("%1\n%2\nnot annotated yet")
                .arg(f->displayName, m_store->absolutePath(f->path));
        if (!f->error.isEmpty())
            return tr("%1\n%2").arg(m_store->absolutePath(f->path), f->error);
        return tr("%1\n%2\nreview: %3 — sharpness %4\n%5")
            .arg(f->displayName, m_store->absolutePath(f->path), keyword(f->reviewState))
            .arg(f->sharpness, 0, 'f', 0)
            .arg(f->flags.isEmpty() ? tr("no flags") : FlagWords::explained(*f));
    case Qt::DecorationRole:
        return stateColour(f->reviewState, needsReview);
    case FrameIdRole:
        return f->id;
    case FlagsRole:
        return f->flags;
    case LabelCountRole:
        return f->labelCount;
    case NeedsReviewRole:
        return needsReview;
    case ReviewStateRole:
        return keyword(f->reviewState);
    default:
        return {};
    }
}

} // namespace markerlabel
