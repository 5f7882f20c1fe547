#include "media/duplicatefinder.h"
#include "testsupport.h"

#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

class TestDuplicateFinder : public QObject
{
    Q_OBJECT
private slots:
    // name -> bytes of the files the project has and of those being imported; which are copies.
    void find_data()
    {
        QTest::addColumn<QStringList>("existing");   // "name=bytes"
        QTest::addColumn<QStringList>("candidates"); // "name=bytes"
        QTest::addColumn<QStringList>("duplicates"); // "copy>original"
        QTest::newRow("nothing repeats")
            << QStringList{"a=aaaa"} << QStringList{"b=bbbb", "c=cc"} << QStringList{};
        QTest::newRow("a copy of a project image")
            << QStringList{"a=aaaa"} << QStringList{"b=aaaa"} << QStringList{"b>a"};
        QTest::newRow("same size, other bytes")
            << QStringList{"a=aaaa"} << QStringList{"b=aaab"} << QStringList{};
        QTest::newRow("twice in one import")
            << QStringList{} << QStringList{"a=xyz", "b=xyz", "c=xyz"} << QStringList{"b>a", "c>a"};
        QTest::newRow("empty files are no images")
            << QStringList{"a="} << QStringList{"b="} << QStringList{};
    }
    void find()
    {
        QFETCH(QStringList, existing);
        QFETCH(QStringList, candidates);
        QFETCH(QStringList, duplicates);
        QTemporaryDir dir;
        auto write = [&](const QStringList &specs) {
            QStringList paths;
            for (const QString &spec : specs) {
                const QString path = dir.filePath(spec.section('=', 0, 0) + ".jpg");
                test::writeBytes(path, spec.section('=', 1).toUtf8());
                paths << path;
            }
            return paths;
        };
        const QStringList existingPaths = write(existing);
        const QStringList candidatePaths = write(candidates);
        QStringList found;
        for (const DuplicateFrame &d : DuplicateFinder::find(existingPaths, candidatePaths))
            found << QFileInfo(d.path).completeBaseName() + ">" +
                         QFileInfo(d.original).completeBaseName();
        QCOMPARE(found, duplicates);
    }

    // Identical frames of a video (a robot standing still) are all kept; a path the project has is
    // the frame itself, not a copy.
    void videoFramesAndKnownPathsAreKept()
    {
        QTemporaryDir dir;
        const QString a = dir.filePath("a.jpg"), b = dir.filePath("b.jpg"),
                      c = dir.filePath("c.jpg");
        for (const QString &p : {a, b, c})
            test::writeBytes(p, "same bytes");
        NewFrame still{a, "a.jpg", {}, -1};
        NewFrame video1{b, "v/b.jpg", "video:/v.mp4", 0};
        NewFrame video2{c, "v/c.jpg", "video:/v.mp4", 1};
        QStringList notes;
        const QList<NewFrame> kept =
            DuplicateFinder::withoutDuplicates({{a, {}}}, {still, video1, video2}, &notes);
        QCOMPARE(kept.size(), 3);
        QVERIFY(notes.isEmpty());
        const QList<NewFrame> copies =
            DuplicateFinder::withoutDuplicates({{c, {}}}, {NewFrame{a, "a.jpg", {}, -1}}, &notes);
        QVERIFY(copies.isEmpty());
        QCOMPARE(notes.size(), 1);
        QVERIFY(notes.first().contains("the same image as"));
    }
};

QTEST_GUILESS_MAIN(TestDuplicateFinder)
#include "tst_duplicatefinder.moc"
