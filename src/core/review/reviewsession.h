#pragma once

#include "project/projectstore.h"

#include <QObject>
#include <QUndoStack>

namespace markerlabel {

// The document model of a review: every edit a person makes is a QUndoCommand on this
// session's stack, and each command writes the store in the same step (redo, undo and the
// first push alike), so nothing waits for a save. One stack for the whole project, so undo
// walks back across frames. Lives on the store's thread.
class ReviewSession : public QObject
{
    Q_OBJECT
public:
    explicit ReviewSession(ProjectStore *store, QObject *parent = nullptr);

    ProjectStore *store() const { return m_store; }
    QUndoStack *undoStack() { return &m_undo; }
    const MarkerSet &markers() const { return m_markers; }

    // Frame verdicts.
    bool acceptFrame(qint64 frameId);       // automatic labels become accepted; the frame reviewed
    bool acceptSuggestions(qint64 frameId); // suggestions become accepted
    bool setFrameState(qint64 frameId, ReviewState state);

    // Label edits. A new ID must be in the whitelist.
    bool setLabelMarker(qint64 labelId, int markerId);
    bool moveLabel(qint64 labelId, const Corners &corners); // successive moves of one label merge
    bool rejectLabel(qint64 labelId);
    bool deleteLabel(qint64 labelId);
    qint64 addManualLabel(qint64 frameId, const Corners &corners, int markerId);

    QString lastError() const { return m_lastError; }

    // Used by the commands; not for views.
    bool applyLabel(const Label &label);
    qint64 applyInsert(const Label &label); // the label's id, 0 on failure
    bool applyDelete(const Label &label);
    bool applyFrameState(qint64 frameId, ReviewState state);

signals:
    // Labels or state of a frame changed (an edit, an undo or a redo).
    void frameChanged(qint64 frameId);
    void editFailed(const QString &message);

private:
    bool fail(const QString &message);
    ProjectStore *m_store;
    MarkerSet m_markers;
    QUndoStack m_undo;
    QString m_lastError;
};

} // namespace markerlabel
