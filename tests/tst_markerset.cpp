#include "domain/markerset.h"

#include <QJsonDocument>
#include <QTest>

using namespace markerlabel;

class TestMarkerSet : public QObject
{
    Q_OBJECT
private slots:
    void parseIdList_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<bool>("ok");
        QTest::addColumn<QList<int>>("ids");
        QTest::newRow("single") << "7" << true << QList<int>{7};
        QTest::newRow("list") << "3,1,2" << true << QList<int>{1, 2, 3};
        QTest::newRow("range") << "0-3" << true << QList<int>{0, 1, 2, 3};
        QTest::newRow("range and single") << "5-6,1000" << true << QList<int>{5, 6, 1000};
        QTest::newRow("spaces and duplicates") << " 2 , 1-2 " << true << QList<int>{1, 2};
        QTest::newRow("empty") << "" << false << QList<int>{};
        QTest::newRow("empty entry") << "1,,2" << false << QList<int>{};
        QTest::newRow("backwards") << "9-3" << false << QList<int>{};
        QTest::newRow("word") << "abc" << false << QList<int>{};
        QTest::newRow("negative") << "-4" << false << QList<int>{};
        QTest::newRow("too long") << "0-99999999" << false << QList<int>{};
    }
    void parseIdList()
    {
        QFETCH(QString, text);
        QFETCH(bool, ok);
        QFETCH(QList<int>, ids);
        QString error;
        const std::optional<QList<int>> parsed = MarkerSet::parseIdList(text, &error);
        QCOMPARE(parsed.has_value(), ok);
        if (ok)
            QCOMPARE(*parsed, ids);
        else
            QVERIFY(!error.isEmpty());
    }
    void rcllPreset_data()
    {
        QTest::addColumn<int>("id");
        QTest::addColumn<QString>("name");
        QTest::newRow("cyan CS1 output") << 101 << "C-CS1-O";
        QTest::newRow("cyan CS1 input") << 102 << "C-CS1-I";
        QTest::newRow("cyan RS2 input") << 114 << "C-RS2-I";
        QTest::newRow("cyan BS output") << 121 << "C-BS-O";
        QTest::newRow("magenta DS input") << 232 << "M-DS-I";
        QTest::newRow("magenta SS output") << 241 << "M-SS-O";
    }
    void rcllPreset()
    {
        QFETCH(int, id);
        QFETCH(QString, name);
        const std::optional<MarkerSet> rcll = MarkerSet::preset(QStringLiteral("rcll"));
        QVERIFY(rcll);
        QCOMPARE(rcll->dictionary(), QStringLiteral("DICT_ARUCO_ORIGINAL"));
        QCOMPARE(rcll->classes().size(), 28);
        QCOMPARE(rcll->classFor(id)->name, name);
        QCOMPARE(rcll->classForName(name)->markerId, id);
    }
    void rcllClassIndicesAreDenseInIdOrder()
    {
        const MarkerSet rcll = *MarkerSet::preset(QStringLiteral("RCLL"));
        QCOMPARE(rcll.classFor(101)->classIndex, 0);
        for (int i = 0; i < rcll.classes().size(); ++i)
            QCOMPARE(rcll.classes()[i].classIndex, i);
        QVERIFY(!rcll.allows(301)); // the mobile station marker is not a machine
        QVERIFY(!rcll.allows(1023));
        QVERIFY(!MarkerSet::preset(QStringLiteral("nope")));
    }
    void jsonRoundTrip()
    {
        const MarkerSet set = MarkerSet::fromIds(QStringLiteral("DICT_6X6_250"), {40, 3, 98, 3});
        QCOMPARE(set.whitelist(), (QList<int>{3, 40, 98}));
        QCOMPARE(set.classFor(40)->classIndex, 1);
        const std::optional<MarkerSet> back = MarkerSet::fromJson(set.toJson());
        QVERIFY(back);
        QCOMPARE(*back, set);
    }
    void badJsonIsRefused_data()
    {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("errorPart");
        QTest::newRow("empty") << QByteArray("{}") << "without a dictionary";
        QTest::newRow("no id") << QByteArray(
                                      R"({"dictionary":"D","classes":[{"class":0,"name":"a"}]})")
                               << "without id";
        QTest::newRow("negative class")
            << QByteArray(R"({"dictionary":"D","classes":[{"id":3,"class":-2,"name":"a"}]})")
            << "without id";
        QTest::newRow(
            "ID twice") // found by fuzz_settings_json: the order of equal IDs decided the class
            << QByteArray(
                   R"({"dictionary":"D","classes":[{"id":3,"class":0,"name":"a"},{"id":3,"class":1,"name":"b"}]})")
            << "marker ID 3 twice";
        QTest::newRow("class index twice")
            << QByteArray(
                   R"({"dictionary":"D","classes":[{"id":3,"class":0,"name":"a"},{"id":4,"class":0,"name":"b"}]})")
            << "class index 0 to two markers";
    }
    void badJsonIsRefused()
    {
        QFETCH(QByteArray, json);
        QFETCH(QString, errorPart);
        QString error;
        QVERIFY(!MarkerSet::fromJson(QJsonDocument::fromJson(json).object(), &error));
        QVERIFY2(error.contains(errorPart), qPrintable(error));
    }
};

QTEST_GUILESS_MAIN(TestMarkerSet)
#include "tst_markerset.moc"
