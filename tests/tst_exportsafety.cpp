// A property test of the export planner: random folder states - foreign files (some with the
// export's names), links into and out of the folder, earlier and interrupted exports, our files
// edited or replaced by a user - and after every export, whatever its options, no file the export
// did not create is changed or gone, nothing outside the folder is touched, and the manifest lists
// no foreign file.
#include "export/datasetexporter.h"
#include "export/exportmanifest.h"
#include "exportfixture.h"
#include "files/outputfolder.h"

#include <QFile>
#include <QRandomGenerator>
#include <QTemporaryDir>
#include <QTest>

#include <unistd.h>

using namespace markerlabel;

class TestExportSafety : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;
    QStringList m_exportNames; // what a clean export writes, to give foreign files the same names

    ExportOptions randomOptions(QRandomGenerator &rng, const QString &out) const
    {
        ExportOptions options;
        options.outDir = out;
        options.include = IncludeMode::All;
        options.includeFlagged = true;
        options.format =
            std::array{YoloFormat::Detect, YoloFormat::Obb, YoloFormat::Pose}[rng.bounded(3)];
        options.augment = rng.bounded(3) == 0 ? 1 : 0;
        options.link = std::array{LinkMode::Copy, LinkMode::Copy, LinkMode::Hardlink,
                                  LinkMode::Symlink}[rng.bounded(4)];
        options.force = rng.bounded(2) == 0;
        options.split.seed = rng.bounded(5);
        return options;
    }
    bool exportOnce(const ExportOptions &options, int cancelAfter = -1)
    {
        ExportPlan plan = DatasetExporter(&m_store, options).plan();
        ExportSummary summary;
        QString error;
        return DatasetExporter::write(options, plan, &summary, &error, [&](int done, int) {
            return cancelAfter < 0 || done < cancelAfter;
        });
    }

private slots:
    void initTestCase()
    {
        QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store));
        ExportOptions clean;
        clean.outDir = m_dir.filePath("clean");
        clean.include = IncludeMode::All;
        clean.includeFlagged = true;
        QVERIFY(exportOnce(clean));
        m_exportNames = test::filesUnder(clean.outDir);
        QVERIFY(m_exportNames.size() > 20);
    }

    void randomFolderStatesLoseNothing()
    {
        const QString outside = m_dir.filePath("outside");
        QDir().mkpath(outside + "/sub");
        test::writeBytes(outside + "/precious.txt", "precious");
        test::writeBytes(outside + "/sub/deep.txt", "deep");
        const auto outsideBefore = test::snapshot(outside);
        int exportsRun = 0, exportsRefused = 0;
        for (quint32 seed = 1; seed <= 60; ++seed) {
            QRandomGenerator rng(seed);
            const QString out = m_dir.filePath(QStringLiteral("round%1").arg(seed));
            QDir().mkpath(out);
            // What the user owns in the folder, as it must stay. Kept by the test itself: every
            // entry an export made is the export's, every entry the test made or touched the
            // user's.
            QMap<QString, QByteArray> foreign;
            auto touched = [&](const QString &rel) {
                foreign.insert(rel, test::snapshot(out).value(rel));
            };
            auto addForeign = [&](const QString &rel, const QByteArray &bytes) {
                const QString file = out + u'/' + rel;
                if (QFileInfo(file).isDir() ||
                    QFileInfo(QFileInfo(file).absolutePath()).isSymLink() ||
                    QFileInfo(QFileInfo(file).absolutePath()).isFile())
                    return;
                QDir().mkpath(QFileInfo(file).absolutePath());
                QFile::remove(file);
                test::writeBytes(file, bytes);
                touched(rel);
            };
            // An export, checked as it happens: no foreign entry changed or gone, nothing outside.
            auto checkedExport = [&](const ExportOptions &options, int cancelAfter) {
                const bool ok = exportOnce(options, cancelAfter);
                const auto after = test::snapshot(out);
                for (auto it = foreign.cbegin(); it != foreign.cend(); ++it)
                    if (after.value(it.key()) != it.value())
                        return QStringLiteral("round %1: %2 changed or gone")
                            .arg(seed)
                            .arg(it.key());
                if (test::snapshot(outside) != outsideBefore)
                    return QStringLiteral("round %1: outside the folder changed").arg(seed);
                // A refused export leaves the earlier manifest; one that wrote lists only its own
                // files.
                if (const std::optional<ExportManifest> manifest =
                        ExportManifest::read(out, nullptr);
                    ok && manifest)
                    for (const ManifestFile &f : manifest->files)
                        if (foreign.contains(f.path))
                            return QStringLiteral("round %1: the manifest lists %2")
                                .arg(seed)
                                .arg(f.path);
                ++(ok ? exportsRun : exportsRefused);
                return QString();
            };
            const int steps = rng.bounded(1, 7);
            for (int step = 0; step <= steps; ++step) {
                QString failure;
                switch (step == steps ? 0
                                      : rng.bounded(7)) { // the last step is always a whole export
                case 0:
                    failure = checkedExport(randomOptions(rng, out), -1);
                    break;
                case 1: // interrupted
                    failure = checkedExport(randomOptions(rng, out), rng.bounded(1, 30));
                    break;
                case 2: // foreign files with the export's names, or others
                    for (int k = rng.bounded(1, 6); k > 0; --k) {
                        const QString rel =
                            rng.bounded(2)
                                ? m_exportNames[rng.bounded(qsizetype(m_exportNames.size()))]
                                : QStringLiteral("images/train/mine_%1.jpg").arg(rng.bounded(100));
                        if (rel != QLatin1String(ExportManifest::kFileName))
                            addForeign(rel, "foreign " + QByteArray::number(rng.generate()));
                    }
                    break;
                case 3: { // a link in the folder to something outside it
                    const QStringList names{"data.yaml",        "classes.txt",
                                            "images",           "labels/train",
                                            "images/val/x.jpg", ExportManifest::kFileName};
                    const QString rel = names[rng.bounded(qsizetype(names.size()))];
                    const QString link = out + u'/' + rel;
                    if (QFileInfo(link).exists() || QFileInfo(link).isSymLink() ||
                        QFileInfo(QFileInfo(link).absolutePath()).isSymLink())
                        break;
                    QDir().mkpath(QFileInfo(link).absolutePath());
                    const QString target =
                        rel.contains(u'.') ? outside + "/precious.txt" : outside + "/sub";
                    if (::symlink(QFile::encodeName(target).constData(),
                                  QFile::encodeName(link).constData()) != 0)
                        QFAIL("symlink");
                    touched(rel);
                    break;
                }
                case 4: { // a user edits one of our label files in place
                    QStringList files;
                    for (const QString &rel : test::filesUnder(out).filter(".txt"))
                        if (!foreign.contains(rel) && !QFileInfo(out + u'/' + rel).isSymLink())
                            files << rel;
                    if (files.isEmpty())
                        break;
                    const QString rel = files[rng.bounded(qsizetype(files.size()))];
                    QFile f(out + u'/' + rel);
                    if (f.open(QIODevice::Append))
                        f.write("0 0.5 0.5 0.1 0.1\n");
                    f.close();
                    touched(rel);
                    break;
                }
                case 5: { // a user replaces one of our images with their own
                    const QStringList files = test::filesUnder(out).filter(".jpg");
                    if (!files.isEmpty())
                        addForeign(files[rng.bounded(qsizetype(files.size()))],
                                   "replaced by the user");
                    break;
                }
                case 6: { // an interrupted export with --force over whatever is there
                    ExportOptions options = randomOptions(rng, out);
                    options.force = true;
                    failure = checkedExport(options, rng.bounded(1, 10));
                    break;
                }
                }
                QVERIFY2(failure.isEmpty(), qPrintable(failure));
            }
        }
        // The project's own images inside --out (the folder they are in, a parent of it, the folder
        // of the project itself), with and without --force: refused, nothing changed.
        for (const QString &out :
             {m_dir.filePath("demo/stills"), m_dir.filePath("demo"), m_dir.path()}) {
            for (bool force : {false, true}) {
                QRandomGenerator rng(7);
                ExportOptions options = randomOptions(rng, out);
                options.force = force;
                const auto before = test::snapshot(m_dir.filePath("demo"));
                QVERIFY2(!exportOnce(options), qPrintable(out));
                QCOMPARE(test::snapshot(m_dir.filePath("demo")), before);
                QVERIFY(!QFileInfo::exists(out + "/data.yaml"));
            }
        }
        // Both outcomes were exercised: exports that wrote, and refusals (links, foreign
        // data.yaml).
        QVERIFY(exportsRun > 5);
        QVERIFY(exportsRefused > 5);
    }
};

QTEST_GUILESS_MAIN(TestExportSafety)
#include "tst_exportsafety.moc"
