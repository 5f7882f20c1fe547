#include "review/reviewsession.h"

#include <QUndoCommand>

namespace markerlabel {

namespace {
enum CommandId { MoveLabelId = 1 };

// A label's fields before and after one edit.
class ChangeLabelCommand : public QUndoCommand
{
public:
    ChangeLabelCommand(ReviewSession *session, Label before, Label after, const QString &text,
                       bool isMove, QUndoCommand *parent = nullptr)
        : QUndoCommand(text, parent)
        , m_session(session)
        , m_before(std::move(before))
        , m_after(std::move(after))
        , m_isMove(isMove)
    {}
    void redo() override { m_session->applyLabel(m_after); }
    void undo() override { m_session->applyLabel(m_before); }
    int id() const override { return m_isMove ? MoveLabelId : -1; }
    bool mergeWith(const QUndoCommand *other) override
    {
        const auto *next = static_cast<const ChangeLabelCommand *>(other);
        if (next->m_after.id != m_after.id)
            return false;
        m_after = next->m_after; // a drag in many steps undoes in one
        return true;
    }

private:
    ReviewSession *m_session;
    Label m_before;
    Label m_after;
    bool m_isMove;
};

// Adds a label (or, reversed, deletes one); the row keeps its id across undo and redo.
class InsertLabelCommand : public QUndoCommand
{
public:
    InsertLabelCommand(ReviewSession *session, Label label, bool remove, const QString &text)
        : QUndoCommand(text)
        , m_session(session)
        , m_label(std::move(label))
        , m_remove(remove)
    {}
    void redo() override { m_remove ? remove() : insert(); }
    void undo() override { m_remove ? insert() : remove(); }
    qint64 labelId() const { return m_label.id; }

private:
    // The first insert picks the id; later ones put the row back under it.
    void insert() { m_label.id = m_session->applyInsert(m_label); }
    void remove() { m_session->applyDelete(m_label); }

private:
    ReviewSession *m_session;
    Label m_label;
    bool m_remove;
};

class FrameStateCommand : public QUndoCommand
{
public:
    FrameStateCommand(ReviewSession *session, qint64 frameId, ReviewState before, ReviewState after,
                      QUndoCommand *parent = nullptr)
        : QUndoCommand(parent)
        , m_session(session)
        , m_frameId(frameId)
        , m_before(before)
        , m_after(after)
    {}
    void redo() override { m_session->applyFrameState(m_frameId, m_after); }
    void undo() override { m_session->applyFrameState(m_frameId, m_before); }

private:
    ReviewSession *m_session;
    qint64 m_frameId;
    ReviewState m_before;
    ReviewState m_after;
};
} // namespace

ReviewSession::ReviewSession(ProjectStore *store, QObject *parent)
    : QObject(parent)
    , m_store(store)
    , m_markers(store->markerSet().value_or(MarkerSet()))
{}

bool ReviewSession::fail(const QString &message)
{
    m_lastError = message;
    emit editFailed(message);
    return false;
}

bool ReviewSession::acceptFrame(qint64 frameId)
{
    const std::optional<Frame> frame = m_store->frame(frameId);
    if (!frame)
        return fail(tr("frame %1 is not in the project").arg(frameId));
    auto *macro = new QUndoCommand(tr("Accept %1").arg(frame->displayName));
    for (const Label &label : m_store->labels(frameId)) {
        if (label.status != LabelStatus::Auto)
            continue;
        Label accepted = label;
        accepted.status = LabelStatus::Accepted;
        new ChangeLabelCommand(this, label, accepted, QString(), false, macro);
    }
    new FrameStateCommand(this, frameId, frame->reviewState, ReviewState::Reviewed, macro);
    m_undo.push(macro);
    return true;
}

bool ReviewSession::acceptSuggestions(qint64 frameId)
{
    auto *macro = new QUndoCommand(tr("Accept suggestions"));
    for (const Label &label : m_store->labels(frameId)) {
        if (label.status != LabelStatus::Suggested)
            continue;
        Label accepted = label;
        accepted.status = LabelStatus::Accepted;
        new ChangeLabelCommand(this, label, accepted, QString(), false, macro);
    }
    if (macro->childCount() == 0) {
        delete macro;
        return false;
    }
    m_undo.push(macro);
    return true;
}

bool ReviewSession::setFrameState(qint64 frameId, ReviewState state)
{
    const std::optional<Frame> frame = m_store->frame(frameId);
    if (!frame)
        return fail(tr("frame %1 is not in the project").arg(frameId));
    if (frame->reviewState == state)
        return true;
    // A negative is a frame with no marker: one with labels would go into a dataset as a
    // background that contradicts its own labels.
    if (state == ReviewState::Negative) {
        int active = 0;
        for (const Label &l : m_store->labels(frameId))
            active += l.status != LabelStatus::Rejected ? 1 : 0;
        if (active > 0)
            return fail(tr("%1 has %n label(s): delete or reject them before marking it negative "
                           "(X excludes the frame)",
                           nullptr, active)
                            .arg(frame->displayName));
    }
    auto *command = new FrameStateCommand(this, frameId, frame->reviewState, state);
    command->setText(tr("Mark %1 %2").arg(frame->displayName, keyword(state)));
    m_undo.push(command);
    return true;
}

bool ReviewSession::setLabelMarker(qint64 labelId, int markerId)
{
    const std::optional<Label> label = m_store->label(labelId);
    if (!label)
        return fail(tr("label %1 is not in the project").arg(labelId));
    const std::optional<MarkerClass> cls = m_markers.classFor(markerId);
    if (!cls)
        return fail(tr("ID %1 is not in the project's whitelist").arg(markerId));
    Label changed = *label;
    changed.markerId = markerId;
    changed.classIndex = cls->classIndex;
    changed.status = LabelStatus::Accepted; // a person decided this ID
    // A corrected ID is the person's label; the original read stays in `pass` for the report.
    const bool personsOwn =
        label->source == LabelSource::Manual && label->status != LabelStatus::Auto;
    if (markerId != label->markerId && !personsOwn) {
        changed.source = LabelSource::Manual;
        changed.pass = QStringLiteral("corrected from %1 (%2 %3)")
                           .arg(label->markerId)
                           .arg(keyword(label->source), label->pass);
    }
    m_undo.push(
        new ChangeLabelCommand(this, *label, changed, tr("Set ID %1").arg(markerId), false));
    return true;
}

bool ReviewSession::moveLabel(qint64 labelId, const Corners &corners)
{
    const std::optional<Label> label = m_store->label(labelId);
    if (!label)
        return fail(tr("label %1 is not in the project").arg(labelId));
    Label moved = *label;
    moved.corners = corners;
    moved.box = boundingBox(corners);
    if (moved.status == LabelStatus::Auto)
        moved.status = LabelStatus::Accepted;
    m_undo.push(new ChangeLabelCommand(this, *label, moved, tr("Move label"), true));
    return true;
}

bool ReviewSession::rejectLabel(qint64 labelId)
{
    const std::optional<Label> label = m_store->label(labelId);
    if (!label)
        return fail(tr("label %1 is not in the project").arg(labelId));
    Label rejected = *label;
    rejected.status = LabelStatus::Rejected;
    m_undo.push(new ChangeLabelCommand(this, *label, rejected, tr("Reject label"), false));
    return true;
}

bool ReviewSession::deleteLabel(qint64 labelId)
{
    const std::optional<Label> label = m_store->label(labelId);
    if (!label)
        return fail(tr("label %1 is not in the project").arg(labelId));
    m_undo.push(new InsertLabelCommand(this, *label, true, tr("Delete label")));
    return true;
}

qint64 ReviewSession::addManualLabel(qint64 frameId, const Corners &corners, int markerId)
{
    const std::optional<MarkerClass> cls = m_markers.classFor(markerId);
    if (!cls) {
        fail(tr("ID %1 is not in the project's whitelist").arg(markerId));
        return 0;
    }
    Label label;
    label.frameId = frameId;
    label.markerId = markerId;
    label.classIndex = cls->classIndex;
    label.corners = corners;
    label.box = boundingBox(corners);
    label.source = LabelSource::Manual;
    label.status = LabelStatus::Accepted;
    auto *command = new InsertLabelCommand(this, label, false, tr("Draw label %1").arg(markerId));
    m_undo.push(command); // runs redo(), which stores the label
    return command->labelId();
}

bool ReviewSession::applyLabel(const Label &label)
{
    if (!m_store->updateLabel(label))
        return fail(m_store->lastError());
    emit frameChanged(label.frameId);
    return true;
}

qint64 ReviewSession::applyInsert(const Label &label)
{
    const qint64 id = m_store->insertLabel(label);
    if (id == 0) {
        fail(m_store->lastError());
        return 0;
    }
    emit frameChanged(label.frameId);
    return id;
}

bool ReviewSession::applyDelete(const Label &label)
{
    if (!m_store->deleteLabel(label.id))
        return fail(m_store->lastError());
    emit frameChanged(label.frameId);
    return true;
}

bool ReviewSession::applyFrameState(qint64 frameId, ReviewState state)
{
    if (!m_store->setReviewState(frameId, state))
        return fail(m_store->lastError());
    emit frameChanged(frameId);
    return true;
}

} // namespace markerlabel
