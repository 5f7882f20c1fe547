#include "review/framelistmodel.h"

namespace markerlabel {

FrameListModel::FrameListModel(QObject *parent)
    : QAbstractListModel(parent)
{
}

void FrameListModel::reload(const ProjectStore &store)
{
    beginResetModel();
    m_frames = store.frames();
    endResetModel();
}

int FrameListModel::rowCount(const QModelIndex &parent) const
{
    return parent.isValid() ? 0 : int(m_frames.size());
}

QVariant FrameListModel::data(const QModelIndex &index, int role) const
{
    if (!index.isValid() || index.row() >= m_frames.size())
        return {};
    const Frame &f = m_frames.at(index.row());
    const bool needsReview = f.flags.contains(QLatin1String(flag::NeedsReview));
    switch (role) {
    case Qt::DisplayRole:
        return QStringLiteral("%1  (%2)%3").arg(f.displayName).arg(f.labelCount).arg(needsReview ? QStringLiteral("  !") : QString());
    case Qt::ToolTipRole:
        return f.error.isEmpty() ? f.flags.join(QStringLiteral(", ")) : f.error;
    case FrameIdRole:
        return f.id;
    case FlagsRole:
        return f.flags;
    case LabelCountRole:
        return f.labelCount;
    case NeedsReviewRole:
        return needsReview;
    case PathRole:
        return f.path;
    default:
        return {};
    }
}

} // namespace markerlabel
