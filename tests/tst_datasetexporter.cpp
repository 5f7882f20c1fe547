#include "export/datasetexporter.h"
#include "export/datasetvalidator.h"
#include "exportfixture.h"

#include <QCryptographicHash>
#include <QDirIterator>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTemporaryDir>
#include <QTest>

#include <sys/stat.h>

using namespace markerlabel;

namespace {
QByteArray hashOf(const QString &path)
{
    QFile f(path);
    f.open(QIODevice::ReadOnly);
    return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}
} // namespace

class TestDatasetExporter : public QObject
{
    Q_OBJECT
private:
    QTemporaryDir m_dir;
    ProjectStore m_store;
    int m_outs = 0;
    QString newOut() { return m_dir.filePath(QStringLiteral("out%1").arg(m_outs++)); }
    bool run(ExportOptions options, ExportPlan *plan = nullptr, ExportSummary *summary = nullptr,
             QString *error = nullptr)
    {
        return DatasetExporter::exportProject(&m_store, options, plan, summary, error);
    }

private slots:
    void initTestCase()
    {
        QVERIFY(test::makeReviewedProject(m_dir.path(), m_dir.filePath("p.mlproj"), m_store));
    }

    void writesAnUltralyticsLayout()
    {
        ExportOptions options;
        options.outDir = newOut();
        ExportPlan plan;
        ExportSummary summary;
        QString error;
        QVERIFY2(run(options, &plan, &summary, &error),
                 qPrintable(error + summary.problems.join('\n')));
        const QDir out(options.outDir);
        for (const char *path : {"data.yaml", "classes.txt", "markerlabel-manifest.json",
                                 "images/train", "images/val", "labels/train", "labels/val"})
            QVERIFY2(out.exists(QString::fromLatin1(path)), path);
        QFile yaml(out.filePath("data.yaml"));
        yaml.open(QIODevice::ReadOnly);
        const QString text = QString::fromUtf8(yaml.readAll());
        QVERIFY(text.contains("yolo detect train data=" + out.absoluteFilePath("data.yaml") +
                              " fliplr=0"));
        QVERIFY(text.contains("nc: 28"));
        QVERIFY(text.contains("0: 'C-CS1-O'"));
        QFile classes(out.filePath("classes.txt"));
        classes.open(QIODevice::ReadOnly);
        QCOMPARE(classes.readAll().split('\n').first(), QByteArray("C-CS1-O"));
        // Each image has its label file; the manifest lists every file written.
        QStringList images, labels;
        for (const QString &f : test::filesUnder(options.outDir)) {
            if (f.startsWith("images/"))
                images << f;
            if (f.startsWith("labels/"))
                labels << f;
        }
        QCOMPARE(images.size(), summary.images);
        QCOMPARE(labels.size(), images.size());
        QFile manifestFile(out.filePath("markerlabel-manifest.json"));
        manifestFile.open(QIODevice::ReadOnly);
        const QJsonArray listed =
            QJsonDocument::fromJson(manifestFile.readAll()).object().value("files").toArray();
        QCOMPARE(listed.size(), images.size() + labels.size() + 2);
        // Copies keep the original bytes.
        const ExportItem &first = plan.items.first();
        QCOMPARE(hashOf(out.filePath(
                     QStringLiteral("images/%1/%2.jpg").arg(keyword(first.split), first.name))),
                 hashOf(first.source));
        QCOMPARE(DatasetValidator::validate(options.outDir, YoloFormat::Detect), QStringList());
        QVERIFY(summary.backgrounds >= 1); // the negatives, within the 10 % share
        QVERIFY(DatasetExporter::summaryText(plan, &summary).contains("left out"));
    }

    // Images that vanished or were overwritten with something else after annotation are named and
    // left out; everything else is written, and the dataset is valid without them.
    void brokenSourcesAreSkippedAndTheRestWritten()
    {
        ExportOptions options;
        options.outDir = newOut();
        options.augment = 1;
        ExportPlan plan = DatasetExporter(&m_store, options).plan();
        QVERIFY(plan.items.size() > 4);
        int gone = -1, garbage = -1;
        for (int i = 0; i < plan.items.size() && (gone < 0 || garbage < 0); ++i)
            if (plan.items[i].split == Split::Train && !plan.items[i].labels.isEmpty())
                (gone < 0 ? gone : garbage) = i;
        QVERIFY(gone >= 0 && garbage >= 0);
        plan.items[gone].source = m_dir.filePath("vanished.jpg");
        test::writeBytes(m_dir.filePath("overwritten.jpg"), "this is a text file now");
        plan.items[garbage].source = m_dir.filePath("overwritten.jpg");
        ExportSummary summary;
        QString error;
        QVERIFY2(DatasetExporter::write(options, plan, &summary, &error),
                 qPrintable(error + summary.problems.join('\n')));
        QCOMPARE(summary.skipped.size(), 2);
        QVERIFY(summary.skipped[0].contains("vanished.jpg") && summary.skipped[0].contains("gone"));
        QVERIFY(summary.skipped[1].contains("overwritten.jpg"));
        QCOMPARE(summary.images, plan.items.size() - 2);
        QVERIFY(!QFile::exists(
            QStringLiteral("%1/images/train/%2.jpg").arg(options.outDir, plan.items[gone].name)));
        QVERIFY(!QFile::exists(QStringLiteral("%1/images/train/%2_aug1.jpg")
                                   .arg(options.outDir, plan.items[gone].name)));
        QVERIFY(!summary.newSplits.contains(plan.items[gone].frame.id));
        QCOMPARE(DatasetValidator::validate(options.outDir, YoloFormat::Detect), QStringList());
        QVERIFY(DatasetExporter::summaryText(plan, &summary)
                    .contains("skipped: " + m_dir.filePath("vanished.jpg")));
    }

    void whatGoesIn()
    {
        const QHash<qint64, QList<Label>> all = m_store.labelsByFrame();
        QHash<qint64, Frame> frames;
        for (const Frame &f : m_store.frames())
            frames.insert(f.id, f);
        auto planFor = [&](IncludeMode include, bool flagged) {
            ExportOptions options;
            options.include = include;
            options.includeFlagged = flagged;
            options.negatives = 1.0;
            return DatasetExporter(&m_store, options).plan();
        };
        const ExportPlan accepted = planFor(IncludeMode::Accepted, false);
        const ExportPlan everything = planFor(IncludeMode::All, false);
        const ExportPlan flagged = planFor(IncludeMode::All, true);
        const ExportPlan reviewed = planFor(IncludeMode::Reviewed, false);
        QVERIFY(accepted.items.size() < everything.items.size());
        QVERIFY(everything.items.size() < flagged.items.size());
        QCOMPARE(reviewed.items.size(),
                 accepted.items.size()); // only reviewed frames carry accepted labels here
        for (const ExportItem &item : accepted.items) {
            const Frame &f = frames.value(item.frame.id);
            QVERIFY(f.reviewState == ReviewState::Reviewed ||
                    f.reviewState == ReviewState::Negative);
            for (const Label &l : item.labels)
                QCOMPARE(l.status, LabelStatus::Accepted); // rejected labels never
        }
        for (const ExportItem &item : everything.items) {
            const Frame &f = frames.value(item.frame.id);
            QVERIFY(f.reviewState != ReviewState::Excluded);
            QVERIFY(f.reviewState != ReviewState::Unreviewed || !f.flags.contains("needs_review"));
            QVERIFY(!item.labels.isEmpty() ||
                    f.reviewState == ReviewState::Negative); // no unconfirmed backgrounds
        }
        QVERIFY(accepted.leftOut.contains("excluded by a person"));
        QVERIFY(accepted.leftOut.contains("unreviewed automatic labels (see --include all)"));
        QVERIFY(everything.leftOut.contains("flagged needs_review and not reviewed"));
        int rejectedSeen = 0;
        for (const QList<Label> &labels : all)
            for (const Label &l : labels)
                rejectedSeen += l.status == LabelStatus::Rejected;
        QCOMPARE(rejectedSeen, 1);
        QCOMPARE(flagged.labels + rejectedSeen, [&] {
            int n = 0;
            for (const ExportItem &i : flagged.items)
                n += int(all.value(i.frame.id).size());
            return n;
        }());
    }

    void negativesShare_data()
    {
        QTest::addColumn<double>("share");
        QTest::addColumn<int>("maxBackgrounds");
        QTest::newRow("none") << 0.0 << 0;
        QTest::newRow("all") << 1.0 << 2;
    }
    void negativesShare()
    {
        QFETCH(double, share);
        QFETCH(int, maxBackgrounds);
        ExportOptions options;
        options.negatives = share;
        const ExportPlan plan = DatasetExporter(&m_store, options).plan();
        QCOMPARE(plan.split.backgrounds[0] + plan.split.backgrounds[1] + plan.split.backgrounds[2],
                 maxBackgrounds);
    }

    void formats_data()
    {
        QTest::addColumn<int>("format");
        QTest::addColumn<int>("columns");
        QTest::newRow("detect") << int(YoloFormat::Detect) << 5;
        QTest::newRow("obb") << int(YoloFormat::Obb) << 9;
        QTest::newRow("pose") << int(YoloFormat::Pose) << 17;
    }
    void formats()
    {
        QFETCH(int, format);
        QFETCH(int, columns);
        ExportOptions options;
        options.outDir = newOut();
        options.format = YoloFormat(format);
        QString error;
        QVERIFY2(run(options, nullptr, nullptr, &error), qPrintable(error));
        int lines = 0;
        for (const QString &f : test::filesUnder(options.outDir + "/labels")) {
            QFile file(options.outDir + "/labels/" + f);
            file.open(QIODevice::ReadOnly);
            for (const QByteArray &line : file.readAll().split('\n'))
                if (!line.isEmpty()) {
                    QCOMPARE(int(line.split(' ').size()), columns);
                    ++lines;
                }
        }
        QVERIFY(lines > 0);
        QFile yaml(options.outDir + "/data.yaml");
        yaml.open(QIODevice::ReadOnly);
        QCOMPARE(yaml.readAll().contains("kpt_shape: [4, 3]"),
                 YoloFormat(format) == YoloFormat::Pose);
    }

    void reexportReplacesOnlyItsOwnFiles()
    {
        ExportOptions options;
        options.outDir = newOut();
        QVERIFY(run(options));
        const QStringList first = test::filesUnder(options.outDir);
        test::writeBytes(options.outDir + "/notes.txt", "mine");
        test::writeBytes(options.outDir + "/images/train/mine.md", "mine");
        test::writeBytes(options.outDir + "/labels/train.cache", "stale");
        // Exclude one exported frame, then export again into the same folder.
        ReviewSession session(&m_store);
        const ExportPlan plan = DatasetExporter(&m_store, options).plan();
        const ExportItem gone = plan.items.first();
        QVERIFY(session.setFrameState(gone.frame.id, ReviewState::Excluded));
        QString error;
        QVERIFY2(run(options, nullptr, nullptr, &error), qPrintable(error));
        const QStringList second = test::filesUnder(options.outDir);
        QVERIFY(second.contains("notes.txt"));
        QVERIFY(second.contains("images/train/mine.md"));
        QVERIFY(!second.contains("labels/train.cache"));
        const QString goneImage =
            QStringLiteral("images/%1/%2.jpg").arg(keyword(gone.split), gone.name);
        QVERIFY(first.contains(goneImage));
        QVERIFY(!second.contains(goneImage));
        session.undoStack()->undo();
    }

    void refusesAForeignFolderUnlessForced()
    {
        ExportOptions options;
        options.outDir = newOut();
        QDir().mkpath(options.outDir);
        test::writeBytes(options.outDir + "/thesis.tex", "precious");
        QString error;
        QVERIFY(!run(options, nullptr, nullptr, &error));
        QVERIFY(error.contains("not empty"));
        QCOMPARE(test::filesUnder(options.outDir), QStringList{"thesis.tex"});
        options.force = true;
        QVERIFY(run(options, nullptr, nullptr, &error));
        QVERIFY(test::filesUnder(options.outDir).contains("thesis.tex"));
    }

    // Whenever an export could be killed, the folder's manifest lists every file in it, so the
    // next export recognises the folder as its own and removes exactly what an earlier one wrote.
    void aManifestCoversTheFolderAtEveryMoment()
    {
        ExportOptions options;
        options.outDir = newOut();
        options.augment = 2;
        QVERIFY(run(options));
        const QStringList augmented = test::filesUnder(options.outDir).filter("_aug");
        QVERIFY(!augmented.isEmpty());
        options.augment = 0;
        const QString manifestPath = QDir(options.outDir).filePath(DatasetExporter::kManifest);
        int ticks = 0;
        QStringList uncovered;
        bool oldFilesLeft = false;
        const DatasetExporter::Progress check = [&](int, int) {
            ++ticks;
            QFile file(manifestPath);
            if (!file.open(QIODevice::ReadOnly)) {
                uncovered << "(no manifest)";
                return true;
            }
            QStringList listed;
            for (const QJsonValue &v :
                 QJsonDocument::fromJson(file.readAll()).object().value("files").toArray())
                listed << v.toString();
            for (const QString &f : test::filesUnder(options.outDir))
                if (f != QLatin1String(DatasetExporter::kManifest) && !listed.contains(f))
                    uncovered << f;
            for (const QString &f : augmented)
                oldFilesLeft = oldFilesLeft || QFile::exists(QDir(options.outDir).filePath(f));
            return true;
        };
        QString error;
        QVERIFY2(DatasetExporter::exportProject(&m_store, options, nullptr, nullptr, &error, check),
                 qPrintable(error));
        QVERIFY(ticks > 10);
        QVERIFY2(uncovered.isEmpty(), qPrintable(uncovered.join(", ")));
        QVERIFY(!oldFilesLeft); // gone before the first new file is written
        QVERIFY(test::filesUnder(options.outDir).filter("_aug").isEmpty());
    }

    // QSaveFile's temporary of the manifest (a kill during the first write, on a file system
    // without O_TMPFILE) is ours; a look-alike of somebody else's file is not.
    void saveFileLeftovers_data()
    {
        QTest::addColumn<QString>("entry");
        QTest::addColumn<bool>("ours");
        QTest::newRow("manifest temporary")
            << QStringLiteral("%1.Ab12Cd").arg(DatasetExporter::kManifest) << true;
        QTest::newRow("data.yaml temporary") << QStringLiteral("data.yaml.x9Y8z7") << true;
        QTest::newRow("foreign file") << QStringLiteral("notes.txt.Ab12Cd") << false;
        QTest::newRow("longer suffix") << QStringLiteral("data.yaml.backup1") << false;
    }
    void saveFileLeftovers()
    {
        QFETCH(QString, entry);
        QFETCH(bool, ours);
        ExportOptions options;
        options.outDir = newOut();
        QDir().mkpath(options.outDir);
        test::writeBytes(QDir(options.outDir).filePath(entry), "half written");
        QString error;
        QCOMPARE(run(options, nullptr, nullptr, &error), ours);
        QCOMPARE(QFile::exists(QDir(options.outDir).filePath(entry)), !ours);
        if (!ours)
            QVERIFY(error.contains("not empty"));
    }

    void safeStems_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QString>("stem");
        QTest::newRow("plain") << "IMG_0001.jpg"
                               << "IMG_0001";
        QTest::newRow("folders") << "run 3/cam/f_01.png"
                                 << "run_3__cam__f_01";
        QTest::newRow("dot dot") << "../../etc/passwd.jpg"
                                 << "etc__passwd";
        QTest::newRow("absolute") << "/root/.ssh/id.jpg"
                                  << "root__ssh__id";
        QTest::newRow("hidden") << ".x.jpg"
                                << "x";
        QTest::newRow("umlaut") << "Ärger.jpg"
                                << "_rger";
        QTest::newRow("only dots") << "../...jpg"
                                   << "frame";
    }
    void safeStems()
    {
        QFETCH(QString, name);
        QFETCH(QString, stem);
        QCOMPARE(DatasetExporter::safeStem(name), stem);
    }

    void hostileNamesStayInside()
    {
        QTemporaryDir dir;
        ProjectStore store;
        QVERIFY(
            store.open(dir.filePath("h.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        store.setMarkerSet(*MarkerSet::preset("rcll"));
        QStringList names{"../../escape.png", "/tmp/abs.png", "a/../../../b.png", "ok.png"};
        QList<NewFrame> frames;
        for (int i = 0; i < names.size(); ++i) {
            const QString file = dir.filePath(QStringLiteral("img%1.png").arg(i));
            test::writeBytes(file,
                             test::encode(test::imageWithMarker(101 + i % 2, 100, 50, 50), ".png"));
            frames.append({file, names[i], "", -1});
        }
        store.addSources({Source{SourceKind::Folder, dir.path(), {}, {}}});
        store.addFrames(frames);
        ReviewSession session(&store);
        for (const Frame &f : store.frames()) {
            FrameDetection d;
            d.frameId = f.id;
            d.ok = true;
            d.width = 640;
            d.height = 480;
            Label l;
            l.markerId = 101;
            l.classIndex = 0;
            l.corners = {QPointF(50, 50), QPointF(150, 50), QPointF(150, 150), QPointF(50, 150)};
            d.labels = {l};
            store.saveDetection(d);
            session.acceptFrame(f.id);
        }
        ExportOptions options;
        options.outDir = dir.filePath("out/ds");
        options.split.ratios = {0.5, 0.5, 0};
        const QStringList before = test::filesUnder(dir.path());
        QString error;
        QVERIFY2(DatasetExporter::exportProject(&store, options, nullptr, nullptr, &error),
                 qPrintable(error));
        // Everything new is inside the dataset folder.
        for (const QString &f : test::filesUnder(dir.path()))
            QVERIFY2(before.contains(f) || f.startsWith("out/ds/"), qPrintable(f));
        QCOMPARE(test::filesUnder(options.outDir).filter("images/").size(), 4);
    }

    void linkModes_data()
    {
        QTest::addColumn<int>("mode");
        QTest::newRow("hardlink") << int(LinkMode::Hardlink);
        QTest::newRow("symlink") << int(LinkMode::Symlink);
    }
    void linkModes()
    {
        QFETCH(int, mode);
        ExportOptions options;
        options.outDir = newOut();
        options.link = LinkMode(mode);
        ExportPlan plan;
        QVERIFY(run(options, &plan));
        const ExportItem &item = plan.items.first();
        const QString written = QStringLiteral("%1/images/%2/%3.jpg")
                                    .arg(options.outDir, keyword(item.split), item.name);
        if (LinkMode(mode) == LinkMode::Symlink) {
            QVERIFY(QFileInfo(written).isSymLink());
            QCOMPARE(QFileInfo(written).canonicalFilePath(),
                     QFileInfo(item.source).canonicalFilePath());
        } else {
            struct stat a {
            }, b{};
            QCOMPARE(::stat(QFile::encodeName(written).constData(), &a), 0);
            QCOMPARE(::stat(QFile::encodeName(item.source).constData(), &b), 0);
            QCOMPARE(a.st_ino, b.st_ino);
        }
    }

    void splitsAreRememberedAcrossExports()
    {
        ExportOptions options;
        options.outDir = newOut();
        options.split.seed = 1;
        ExportPlan first;
        QVERIFY(run(options, &first));
        options.outDir = newOut();
        options.split.seed = 2;
        ExportPlan second;
        QVERIFY(run(options, &second));
        QHash<qint64, Split> before;
        for (const ExportItem &i : first.items)
            before.insert(i.frame.id, i.split);
        for (const ExportItem &i : second.items)
            if (before.contains(i.frame.id))
                QCOMPARE(i.split, before.value(i.frame.id));
        // With --resplit the remembered splits give way to the seed's: some seed moves a frame
        // (any one seed may happen to draw the same split for the few groups there are).
        options.resplit = true;
        int moved = 0;
        for (quint64 seed = 2; seed < 12 && moved == 0; ++seed) {
            options.split.seed = seed;
            const ExportPlan fresh = DatasetExporter(&m_store, options).plan();
            for (const ExportItem &i : fresh.items)
                moved += before.contains(i.frame.id) && before.value(i.frame.id) != i.split;
        }
        QVERIFY(moved > 0);
    }

    void augmentationAndBlurSynthesis()
    {
        ExportOptions options;
        options.outDir = newOut();
        options.augment = 2;
        options.blurSynthesis = 1;
        options.sharpFrame = 0; // every frame counts as sharp here
        ExportPlan plan;
        ExportSummary summary;
        QString error;
        QVERIFY2(run(options, &plan, &summary, &error), qPrintable(error));
        int labelledTrain = 0;
        for (const ExportItem &i : plan.items)
            labelledTrain += i.split == Split::Train && !i.labels.isEmpty();
        QCOMPARE(summary.augmented, 2 * labelledTrain);
        QCOMPARE(summary.blurred, labelledTrain);
        const QStringList files = test::filesUnder(options.outDir + "/images/train");
        QCOMPARE(int(files.filter("_aug").size()), 2 * labelledTrain);
        QCOMPARE(int(files.filter("_blur").size()), labelledTrain);
        QVERIFY(test::filesUnder(options.outDir + "/images/val")
                    .filter("_aug")
                    .isEmpty()); // only training images
        QCOMPARE(DatasetValidator::validate(options.outDir, YoloFormat::Detect), QStringList());
    }

    void nothingToExportIsAnError()
    {
        QTemporaryDir dir;
        ProjectStore empty;
        QVERIFY(
            empty.open(dir.filePath("e.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        ExportOptions options;
        options.outDir = dir.filePath("out");
        QString error;
        QVERIFY(!DatasetExporter::exportProject(&empty, options, nullptr, nullptr, &error));
        QVERIFY(error.contains("nothing to export"));
    }
};

QTEST_GUILESS_MAIN(TestDatasetExporter)
#include "tst_datasetexporter.moc"
