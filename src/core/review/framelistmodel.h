#pragma once

#include "project/projectstore.h"

#include <QAbstractListModel>

namespace markerlabel {

// The frames of a project as a list model: one row per frame, in import order. Holds only the
// compact per-frame row (no images, no labels), so 100k frames cost a few MB.
class FrameListModel : public QAbstractListModel
{
    Q_OBJECT
public:
    enum Role { FrameIdRole = Qt::UserRole + 1, FlagsRole, LabelCountRole, NeedsReviewRole, PathRole };

    explicit FrameListModel(QObject *parent = nullptr);

    void reload(const ProjectStore &store);
    int rowCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;
    const Frame &frameAt(int row) const { return m_frames.at(row); }

private:
    QList<Frame> m_frames;
};

} // namespace markerlabel
