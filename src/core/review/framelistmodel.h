#pragma once

#include "project/projectstore.h"

#include <QAbstractListModel>
#include <QColor>
#include <QHash>

namespace markerlabel {

// The frames of a project under a filter and a sort order, as a lazy list model: it holds the
// matching frame ids (8 bytes per frame) and fetches rows from the store in pages as views ask
// for them, so 100k frames cost no widget and no query per row.
// A frame that stops matching the filter after an edit stays in the list until refresh(), so
// "accept and go to the next frame" does not make rows jump under the reviewer.
class FrameListModel : public QAbstractListModel
{
    Q_OBJECT
public:
    enum Role {
        FrameIdRole = Qt::UserRole + 1,
        FlagsRole,
        LabelCountRole,
        NeedsReviewRole,
        ReviewStateRole
    };

    explicit FrameListModel(QObject *parent = nullptr);

    // The status squares of the list, as the legend explains them.
    struct StateLook {
        QString name;
        QString meaning;
        QColor colour;
    };
    static QColor stateColour(ReviewState state, bool needsReview);
    static QList<StateLook> stateLooks();

    void setStore(const ProjectStore *store); // nullptr closes
    void setFilter(FrameFilter filter);
    void setFrameSort(FrameSort sort);
    FrameFilter filter() const { return m_filter; }
    FrameSort frameSort() const { return m_sort; }
    void refresh();                    // re-runs the filter
    void refreshFrame(qint64 frameId); // re-reads one row after an edit
    QList<int> filterCounts() const;

    int rowCount(const QModelIndex &parent = {}) const override;
    QVariant data(const QModelIndex &index, int role = Qt::DisplayRole) const override;

    qint64 idAt(int row) const { return m_ids.value(row, 0); }
    int rowOf(qint64 frameId) const;
    Frame frameAt(int row) const;

private:
    const Frame *cached(int row) const;

    const ProjectStore *m_store = nullptr;
    FrameFilter m_filter = FrameFilter::All;
    FrameSort m_sort = FrameSort::ImportOrder;
    QList<qint64> m_ids;
    mutable QHash<qint64, Frame> m_cache;
};

} // namespace markerlabel
