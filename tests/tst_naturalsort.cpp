#include "media/naturalsort.h"

#include <QTest>

using namespace markerlabel;

class TestNaturalSort : public QObject
{
    Q_OBJECT
private slots:
    void order_data()
    {
        QTest::addColumn<QStringList>("input");
        QTest::addColumn<QStringList>("expected");
        QTest::newRow("numbers by value") << QStringList{"img10.jpg", "img2.jpg", "img1.jpg"}
                                          << QStringList{"img1.jpg", "img2.jpg", "img10.jpg"};
        QTest::newRow("leading zeros") << QStringList{"f_0010.png", "f_0009.png", "f_0100.png"}
                                       << QStringList{"f_0009.png", "f_0010.png", "f_0100.png"};
        QTest::newRow("case-insensitive")
            << QStringList{"b.jpg", "A.jpg", "a2.jpg"} << QStringList{"A.jpg", "a2.jpg", "b.jpg"};
        QTest::newRow("folders") << QStringList{"seq10/a.jpg", "seq9/b.jpg", "seq9/a.jpg"}
                                 << QStringList{"seq9/a.jpg", "seq9/b.jpg", "seq10/a.jpg"};
        QTest::newRow("huge numbers")
            << QStringList{"x99999999999999999999999.jpg", "x100000000000000000000000.jpg"}
            << QStringList{"x99999999999999999999999.jpg", "x100000000000000000000000.jpg"};
    }
    void order()
    {
        QFETCH(QStringList, input);
        QFETCH(QStringList, expected);
        naturalSort(input);
        QCOMPARE(input, expected);
    }
    void split_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("prefix");
        QTest::addColumn<qint64>("number");
        QTest::newRow("numbered") << "IMG_0012.jpg"
                                  << "IMG_" << qint64(12);
        QTest::newRow("no number") << "photo.png"
                                   << "photo" << qint64(-1);
        QTest::newRow("only number") << "0003.jpg"
                                     << "" << qint64(3);
        QTest::newRow("number inside") << "cam2_shot.jpg"
                                       << "cam2_shot" << qint64(-1);
    }
    void split()
    {
        QFETCH(QString, name);
        QFETCH(QString, prefix);
        QFETCH(qint64, number);
        const NumberedName n = splitNumberedName(name);
        QCOMPARE(n.prefix, prefix);
        QCOMPARE(n.number, number);
    }
};

QTEST_GUILESS_MAIN(TestNaturalSort)
#include "tst_naturalsort.moc"
