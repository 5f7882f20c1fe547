// The layering of src/core, read off the source tree: the ground floor (domain, files) is the
// bottom, and every include runs downwards — media → detection → project → review → export →
// evaluation → jobs; demo (the generator of the demo data) stands beside project, on detection's
// ArUco adapter and media's blur alone. A new folder must be given its floor here before it can
// be used.
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QRegularExpression>
#include <QTest>

namespace {
const QString kSource = QStringLiteral(MARKERLABEL_TEST_DATA "/../..");

const QHash<QString, int> &floors()
{
    static const QHash<QString, int> f{{"domain", 0}, {"files", 0},     {"bag", 1},
                                       {"media", 1},  {"detection", 2}, {"project", 3},
                                       {"review", 4}, {"export", 5},    {"evaluation", 6},
                                       {"assist", 7}, {"jobs", 8},      {"demo", 3}};
    return f;
}

struct Include {
    QString file;
    int line;
    QString target;
};

QList<Include> includesUnder(const QString &dir)
{
    QList<Include> out;
    static const QRegularExpression include(
        QStringLiteral("^\\s*#\\s*include\\s*[\"<]([^\">]+)[\">]"));
    QDirIterator it(dir, {"*.h", "*.cpp"}, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString path = it.next();
        QFile file(path);
        if (!file.open(QIODevice::ReadOnly))
            continue;
        int line = 0;
        while (!file.atEnd()) {
            ++line;
            const QRegularExpressionMatch m = include.match(QString::fromUtf8(file.readLine()));
            if (m.hasMatch())
                out.append({QDir(dir).relativeFilePath(path), line, m.captured(1)});
        }
    }
    return out;
}
} // namespace

class TestLayering : public QObject
{
    Q_OBJECT
private slots:
    void everyFolderHasAFloor()
    {
        const QStringList folders =
            QDir(kSource + "/src/core").entryList(QDir::Dirs | QDir::NoDotAndDotDot);
        QVERIFY(folders.size() >= floors().size() - 1);
        for (const QString &folder : folders)
            QVERIFY2(floors().contains(folder),
                     qPrintable(QString("src/core/%1 has no floor in tst_layering").arg(folder)));
    }

    // No include runs from a lower floor to a higher one (a value type in the wrong header does).
    void includesRunDownwards()
    {
        QStringList wrong;
        for (const Include &inc : includesUnder(kSource + "/src/core")) {
            const QString from = inc.file.section(u'/', 0, 0);
            const QString to = inc.target.section(u'/', 0, 0);
            if (!inc.target.contains(u'/') || !floors().contains(to))
                continue; // Qt, OpenCV, the standard library
            if (floors().value(to) > floors().value(from))
                wrong << QString("src/core/%1:%2 includes %3 (floor %4 above %5)")
                             .arg(inc.file)
                             .arg(inc.line)
                             .arg(inc.target)
                             .arg(floors().value(to))
                             .arg(floors().value(from));
        }
        QVERIFY2(wrong.isEmpty(), qPrintable(wrong.join(u'\n')));
    }

    // The library knows no widgets: the window and the CLI sit on top of it.
    void coreHasNoWidgets()
    {
        static const QRegularExpression widgets(QStringLiteral(
            "^(QtWidgets|QWidget|QApplication|QDialog|QMainWindow|QLabel|QPushButton|QMessageBox|"
            "QGraphics\\w+|QAbstractItemView|QListView|QTableWidget|QFileDialog)$"));
        QStringList wrong;
        for (const Include &inc : includesUnder(kSource + "/src/core"))
            if (widgets.match(inc.target.section(u'/', 0, 0)).hasMatch() ||
                inc.target.startsWith("QtWidgets/") || inc.target.startsWith("canvas/") ||
                inc.target.startsWith("dialogs/") || inc.target == "mainwindow.h")
                wrong << QString("src/core/%1:%2 includes %3")
                             .arg(inc.file)
                             .arg(inc.line)
                             .arg(inc.target);
        QVERIFY2(wrong.isEmpty(), qPrintable(wrong.join(u'\n')));
        QFile cmake(kSource + "/src/core/CMakeLists.txt");
        QVERIFY(cmake.open(QIODevice::ReadOnly));
        QVERIFY(!cmake.readAll().contains("Widgets"));
    }

    // app/ holds the two main()s and nothing else.
    void appHoldsOnlyTheMains()
    {
        QStringList sources;
        QDirIterator it(kSource + "/app", {"*.h", "*.cpp"}, QDir::Files,
                        QDirIterator::Subdirectories);
        while (it.hasNext())
            sources << QDir(kSource + "/app").relativeFilePath(it.next());
        sources.sort();
        QCOMPARE(sources, (QStringList{"cli/main.cpp", "markerlabel/main.cpp"}));
    }
};

QTEST_MAIN(TestLayering)
#include "tst_layering.moc"
