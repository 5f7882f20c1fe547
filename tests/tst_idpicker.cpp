#include "dialogs/idpicker.h"

#include <QLineEdit>
#include <QListWidget>
#include <QSignalSpy>
#include <QTest>

using namespace markerlabel;

class TestIdPicker : public QObject
{
    Q_OBJECT
private slots:
    void typeAheadPicks_data()
    {
        QTest::addColumn<QString>("typed");
        QTest::addColumn<int>("expected");
        QTest::newRow("exact id") << "121" << 121;
        QTest::newRow("id prefix") << "20" << 201;
        QTest::newRow("name") << "M-DS-I" << 232;
        QTest::newRow("part of a name, any case") << "c-rs2-o" << 113;
    }
    void typeAheadPicks()
    {
        QFETCH(QString, typed);
        QFETCH(int, expected);
        IdPicker picker(*MarkerSet::preset("rcll"));
        picker.show();
        QSignalSpy picked(&picker, &IdPicker::picked);
        auto *input = picker.findChild<QLineEdit *>("idPickerInput");
        QVERIFY(input);
        input->setFocus();
        QTest::keyClicks(input, typed);
        QTest::keyClick(input, Qt::Key_Return);
        QCOMPARE(picked.size(), 1);
        QCOMPARE(picked[0][0].toInt(), expected);
        QCOMPARE(picker.result(), int(QDialog::Accepted));
    }

    void arrowKeysWalkTheNarrowedList()
    {
        IdPicker picker(*MarkerSet::preset("rcll"));
        picker.show();
        auto *input = picker.findChild<QLineEdit *>("idPickerInput");
        QTest::keyClicks(input, "CS1");
        QTest::keyClick(input, Qt::Key_Down);
        QSignalSpy picked(&picker, &IdPicker::picked);
        QTest::keyClick(input, Qt::Key_Return);
        QCOMPARE(picked[0][0].toInt(), 102); // C-CS1-O, then C-CS1-I
    }

    void noMatchPicksNothing()
    {
        IdPicker picker(*MarkerSet::preset("rcll"));
        picker.show();
        QSignalSpy picked(&picker, &IdPicker::picked);
        auto *input = picker.findChild<QLineEdit *>("idPickerInput");
        QTest::keyClicks(input, "999");
        QTest::keyClick(input, Qt::Key_Return);
        QCOMPARE(picked.size(), 0);
    }
};

QTEST_MAIN(TestIdPicker)
#include "tst_idpicker.moc"
