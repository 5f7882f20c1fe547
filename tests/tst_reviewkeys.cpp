// The review keys and what they write: accepting, moving on, correcting an ID, negatives and
// exclusions, undo across frames and filters, the review queue's counts, the filters.
#include "mainwindowfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestReviewKeys : public QObject, protected MainWindowFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }
    void init() { setUpEach(); }
    void cleanup() { tearDownEach(); }

    // Enter in a dropdown picks its entry and nothing else: no frame is accepted behind the
    // user's back. Both with the list open and with the closed combo focused.
    void enterInADropdownAcceptsNothing_data()
    {
        QTest::addColumn<QString>("combo");
        QTest::addColumn<bool>("popupOpen");
        for (const char *combo : {"sortCombo", "filterCombo"})
            for (bool open : {false, true})
                QTest::addRow("%s, list %s", combo, open ? "open" : "closed") << combo << open;
    }
    void enterInADropdownAcceptsNothing()
    {
        QFETCH(QString, combo);
        QFETCH(bool, popupOpen);
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        auto *box = m_window->findChild<QComboBox *>(combo);
        QVERIFY(box);
        box->setFocus();
        QTRY_VERIFY(box->hasFocus());
        const int before = box->currentIndex();
        QWidget *target = box;
        if (popupOpen) {
            box->showPopup();
            QTRY_VERIFY(box->view()->isVisible());
            target = box->view();
        }
        QTest::keyClick(target, Qt::Key_Down);
        QTest::keyClick(target, Qt::Key_Return);
        QTest::keyClick(popupOpen ? static_cast<QWidget *>(box) : target, Qt::Key_Enter);
        QVERIFY(box->currentIndex() != before);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
    }

    // N on a frame with labels is refused with a word; it stays as it was.
    void negativeWithLabelsIsRefused()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId); // refused: the view stays on the frame
        QVERIFY2(m_window->statusBar()->currentMessage().contains("before marking it negative"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        for (const Label &l : storedLabels(frameId))
            QVERIFY(l.status != LabelStatus::Rejected);
    }

    // Undo of a change to a frame outside the current filter shows that frame (the view switches
    // to all frames) and says what was undone.
    void undoShowsAFrameOutsideTheFilter()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        auto *filter = m_window->findChild<QComboBox *>("filterCombo"); // chosen with the keyboard
        filter->setFocus();
        filter->setCurrentIndex(filter->findData(int(FrameFilter::Negatives)) - 1);
        QTest::keyClick(filter, Qt::Key_Down);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::Negatives);
        QCOMPARE(m_window->frameModel()->rowOf(frameId), -1);
        list()->setFocus();
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::All);
        QVERIFY2(m_window->statusBar()->currentMessage().startsWith("Undone:"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QVERIFY(m_window->statusBar()->currentMessage().startsWith("Redone:"));
    }

    // One count of the review queue: after Space on a flagged frame, the window's filter count,
    // the store's summary count and the list's marker agree, and the frame's flags stay visible as
    // history.
    void reviewQueueCountsAgree()
    {
        int row = -1;
        for (int r = 0; r < m_window->frameModel()->rowCount() && row < 0; ++r)
            if (m_window->frameModel()->frameAt(r).flags.contains("needs_review"))
                row = r;
        QVERIFY(row >= 0);
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        const int before = m_window->store()->counts().needsReview;
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(m_window->store()->counts().needsReview, before - 1);
        QCOMPARE(m_window->store()->filterCounts()[int(FrameFilter::NeedsReview)], before - 1);
        QVERIFY(!m_window->frameModel()
                     ->index(m_window->frameModel()->rowOf(frameId))
                     .data(FrameListModel::NeedsReviewRole)
                     .toBool());
        goToRow(m_window->frameModel()->rowOf(frameId));
        auto *info = m_window->findChild<QLabel *>("frameInfo");
        // In words, needs_review left out (the reasons say it), and explained in the tooltip.
        QVERIFY2(info->text().contains("was flagged: ") && !info->text().contains("needs_review") &&
                     !info->text().contains("needs review"),
                 qPrintable(info->text()));
        const QString firstReason =
            storedFrame(frameId)->flags.filter(QRegularExpression("^(?!needs_review$)")).value(0);
        QVERIFY(info->text().contains(FlagWords::name(firstReason)));
        // The flags and labels come before the picture's size and sharpness: a narrow window
        // cuts the one-line header's end off.
        QVERIFY2(info->text().indexOf("was flagged: ") < info->text().indexOf("labels: ") &&
                     info->text().indexOf("labels: ") < info->text().indexOf("sharpness"),
                 qPrintable(info->text()));
        QVERIFY2(info->toolTip().contains(FlagWords::explanation(firstReason)),
                 qPrintable(info->toolTip()));
    }

    void spaceAcceptsAndMovesOn()
    {
        const int row = firstRowWithLabels();
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        for (const Label &l : storedLabels(frameId))
            QCOMPARE(l.status, LabelStatus::Accepted);
        QCOMPARE(list()->currentIndex().row(), row + 1);
        QTest::keyClick(list(), Qt::Key_Return);
        QCOMPARE(storedFrame(m_window->frameModel()->idAt(row + 1))->reviewState,
                 ReviewState::Reviewed);
        QCOMPARE(list()->currentIndex().row(), row + 2);
    }

    void navigationKeys()
    {
        goToRow(3);
        QTest::keyClick(list(), Qt::Key_D);
        QCOMPARE(list()->currentIndex().row(), 4);
        QTest::keyClick(list(), Qt::Key_Right);
        QCOMPARE(list()->currentIndex().row(), 5);
        QTest::keyClick(list(), Qt::Key_A);
        QTest::keyClick(list(), Qt::Key_Left);
        QCOMPARE(list()->currentIndex().row(), 3);
        // J jumps to the next frame that still needs review.
        QTest::keyClick(list(), Qt::Key_J);
        const Frame flagged = m_window->frameModel()->frameAt(list()->currentIndex().row());
        QVERIFY(list()->currentIndex().row() > 3);
        QVERIFY(flagged.flags.contains("needs_review"));
    }

    void typedDigitsCorrectTheId()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::mouseClick(m_window->canvas()->viewport(), Qt::LeftButton, {},
                          onCanvas(centreOf(label)));
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClicks(m_window->canvas()->viewport(),
                         "142"); // no longer RCLL ID starts with 142
        const Label changed = *m_window->store()->label(label.id);
        QCOMPARE(changed.markerId, 142);
        QCOMPARE(changed.classIndex, MarkerSet::preset("rcll")->classFor(142)->classIndex);
        QCOMPARE(changed.status, LabelStatus::Accepted);
        // "10" is not an ID: Enter reports it and changes nothing; Esc cancels a half-typed ID.
        QTest::keyClicks(m_window->canvas()->viewport(), "10");
        QCOMPARE(m_window->typedId(), QStringLiteral("10"));
        QTest::keyClick(m_window->canvas()->viewport(), Qt::Key_Return);
        QCOMPARE(m_window->store()->label(label.id)->markerId, 142);
        QCOMPARE(storedFrame(m_window->currentFrameId())->reviewState,
                 ReviewState::Unreviewed); // Enter did not accept
        QTest::keyClicks(m_window->canvas()->viewport(), "2");
        QTest::keyClick(m_window->canvas()->viewport(), Qt::Key_Escape);
        QVERIFY(m_window->typedId().isEmpty());
        QCOMPARE(m_window->store()->label(label.id)->markerId, 142);
    }

    void pickIdFromTheList()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::keyClick(list(), Qt::Key_Tab);
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClick(list(), Qt::Key_I);
        auto *picker = m_window->findChild<IdPicker *>();
        QVERIFY(picker);
        QTest::keyClicks(picker->findChild<QLineEdit *>("idPickerInput"), "M-SS-I");
        QTest::keyClick(picker->findChild<QLineEdit *>("idPickerInput"), Qt::Key_Return);
        QCOMPARE(m_window->store()->label(label.id)->markerId, 242);
    }

    // The picker opens beside the label, not over it, with the label's ID highlighted.
    void idPickerOpensBesideTheLabelOnItsId()
    {
        goToRow(firstRowWithLabels());
        const Label label = m_window->currentLabels().first();
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_I);
        auto *picker = m_window->findChild<IdPicker *>();
        QVERIFY(picker);
        QTRY_VERIFY(picker->isVisible());
        const QRect onView =
            m_window->canvas()->mapFromScene(boundingBox(label.corners)).boundingRect();
        const QRect box(m_window->canvas()->viewport()->mapToGlobal(onView.topLeft()),
                        onView.size());
        QVERIFY2(!picker->frameGeometry().intersects(box),
                 qPrintable(QString("picker %1,%2 %3x%4 over the box %5,%6 %7x%8")
                                .arg(picker->x())
                                .arg(picker->y())
                                .arg(picker->width())
                                .arg(picker->height())
                                .arg(box.x())
                                .arg(box.y())
                                .arg(box.width())
                                .arg(box.height())));
        auto *ids = picker->findChild<QListWidget *>("idPickerList");
        QCOMPARE(ids->currentItem()->data(Qt::UserRole).toInt(), label.markerId);
        QTest::keyClick(picker->findChild<QLineEdit *>("idPickerInput"),
                        Qt::Key_Return); // Enter keeps it
        QCOMPARE(m_window->store()->label(label.id)->markerId, label.markerId);
    }

    // The label panel lists the frame's labels; a row selected there is the canvas's selection,
    // and the review keys act on it.
    void labelPanelSelectsAndTheKeysWork()
    {
        const int row = firstRowWithLabels();
        goToRow(row);
        QTableWidget *table = m_window->labelPanel()->table();
        QCOMPARE(table->rowCount(), int(m_window->currentLabels().size()));
        const Label label = m_window->currentLabels().last();
        const int panelRow = m_window->labelPanel()->rowOf(label.id);
        QCOMPARE(table->item(panelRow, 0)->text(), QString::number(label.markerId));
        QTest::mouseClick(table->viewport(), Qt::LeftButton, {},
                          table->visualItemRect(table->item(panelRow, 1)).center());
        QCOMPARE(m_window->canvas()->selectedLabelId(), label.id);
        QTest::keyClick(table, Qt::Key_R); // reject, with the focus in the panel
        QCOMPARE(m_window->store()->label(label.id)->status, LabelStatus::Rejected);
        QCOMPARE(table->item(m_window->labelPanel()->rowOf(label.id), 2)->text(),
                 QStringLiteral("rejected"));
        // Tab on the canvas moves the selection; the panel's row follows.
        m_window->canvas()->setFocus();
        QTest::keyClick(m_window->canvas(), Qt::Key_Tab);
        QCOMPARE(m_window->labelPanel()->selectedLabelId(), m_window->canvas()->selectedLabelId());
        QVERIFY(m_window->canvas()->selectedLabelId() != 0);
    }

    // H says that the labels are hidden, and Space does not accept labels nobody can see.
    void hiddenLabelsAreNotAccepted()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        auto *hidden = m_window->findChild<QLabel *>("labelsHidden");
        QVERIFY(!hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_H);
        QVERIFY(hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), frameId);
        QVERIFY2(m_window->statusBar()->currentMessage().contains("hidden"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_H);
        QVERIFY(!hidden->isVisible());
        QTest::keyClick(list(), Qt::Key_Space);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
    }

    // The toolbar's buttons are the same actions as the keys.
    void toolbarAccepts()
    {
        goToRow(0);
        const qint64 frameId = m_window->currentFrameId();
        auto *bar = m_window->findChild<QToolBar *>("mainToolBar");
        QVERIFY(bar && bar->isVisible());
        QWidget *accept = bar->widgetForAction(m_window->reviewAction("accept_next"));
        QVERIFY(accept);
        QVERIFY2(accept->toolTip().contains("Space"), qPrintable(accept->toolTip()));
        QTest::mouseClick(accept, Qt::LeftButton);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Reviewed);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(1));
    }

    void deleteRejectAndUndo()
    {
        goToRow(firstRowWithLabels());
        const qint64 frameId = m_window->currentFrameId();
        const QList<Label> labels = storedLabels(frameId);
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_Delete);
        QCOMPARE(storedLabels(frameId).size(), labels.size() - 1);
        QVERIFY2(m_window->statusBar()->currentMessage().startsWith("Deleted label"),
                 qPrintable(m_window->statusBar()->currentMessage()));
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedLabels(frameId).size(), labels.size());
        QVERIFY(m_window->statusBar()->currentMessage().startsWith("Undone:"));
        QCOMPARE(storedLabels(frameId).first().id, labels.first().id);
        QTest::keyClick(list(), Qt::Key_Tab);
        QTest::keyClick(list(), Qt::Key_R);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Rejected);
        QTest::keyClick(list(), Qt::Key_Z,
                        Qt::ControlModifier | Qt::ShiftModifier); // nothing to redo
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Auto);
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QCOMPARE(m_window->store()->label(labels.first().id)->status, LabelStatus::Rejected);
    }

    void undoWalksBackAcrossFrames()
    {
        goToRow(0);
        const qint64 first = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_Space);
        goToRow(firstRowWithoutLabels(1)); // a negative has no labels
        const qint64 second = m_window->currentFrameId();
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(second)->reviewState, ReviewState::Negative);
        goToRow(10);
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(second)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), second); // undo shows what it changed
        QTest::keyClick(list(), Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(storedFrame(first)->reviewState, ReviewState::Unreviewed);
        QCOMPARE(m_window->currentFrameId(), first);
    }

    void negativeExcludeAndSuggestions()
    {
        const int row = firstRowWithoutLabels();
        goToRow(row);
        const qint64 frameId = m_window->currentFrameId();
        // X and N are verdicts on the frame: like Space they move on to the next one.
        QTest::keyClick(list(), Qt::Key_X);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Excluded);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(row + 1));
        goToRow(row);
        QTest::keyClick(list(), Qt::Key_N);
        QCOMPARE(storedFrame(frameId)->reviewState, ReviewState::Negative);
        QCOMPARE(m_window->currentFrameId(), m_window->frameModel()->idAt(row + 1));
        goToRow(row);
        Label suggestion;
        suggestion.frameId = frameId;
        suggestion.markerId = 101;
        suggestion.classIndex = 0;
        suggestion.corners = {QPointF(10, 10), QPointF(60, 10), QPointF(60, 60), QPointF(10, 60)};
        suggestion.source = LabelSource::Propagated;
        suggestion.status = LabelStatus::Suggested;
        const qint64 id = m_window->store()->insertLabel(suggestion);
        QTest::keyClick(list(), Qt::Key_Y);
        QCOMPARE(m_window->store()->label(id)->status, LabelStatus::Accepted);
    }

    void filtersShowCountsAndHardExamples()
    {
        auto *filter = m_window->findChild<QComboBox *>("filterCombo");
        const QList<int> counts = m_window->store()->filterCounts();
        const int needsReview = filter->findData(int(FrameFilter::NeedsReview));
        QTRY_VERIFY(
            filter->itemText(needsReview)
                .contains(QStringLiteral("(%1)").arg(counts[int(FrameFilter::NeedsReview)])));
        // Choose "Needs review" with the keyboard, as a person would.
        filter->setFocus();
        filter->setCurrentIndex(0);
        QTest::keyClick(filter, Qt::Key_Down);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::NeedsReview);
        QCOMPARE(m_window->frameModel()->rowCount(), counts[int(FrameFilter::NeedsReview)]);
        // Accepting a flagged frame updates the count shown (after a short coalescing delay).
        list()->setFocus();
        QTest::keyClick(list(), Qt::Key_Space);
        QTRY_VERIFY(
            filter->itemText(needsReview)
                .contains(QStringLiteral("(%1)").arg(counts[int(FrameFilter::NeedsReview)] - 1)));
        QTest::keyClick(list(), Qt::Key_E);
        QCOMPARE(m_window->frameModel()->filter(), FrameFilter::HardExamples);
        QCOMPARE(m_window->frameModel()->frameSort(), FrameSort::Sharpness);
        for (int row = 1; row < m_window->frameModel()->rowCount(); ++row)
            QVERIFY(m_window->frameModel()->frameAt(row).sharpness >=
                    m_window->frameModel()->frameAt(row - 1).sharpness);
    }
};

QTEST_MAIN(TestReviewKeys)
#include "tst_reviewkeys.moc"
