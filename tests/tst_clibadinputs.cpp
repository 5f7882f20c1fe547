// Bad inputs through markerlabel-cli: each named with its reason while the run goes on, the image
// corpus through annotate and export, a locked project.
#include "cliappfixture.h"

using namespace markerlabel;
using namespace markerlabel::test;

class TestCliBadInputs : public QObject, protected CliAppFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    void badInputsAreNamedAndTheRunGoesOn()
    {
        QDir().mkpath(path("mixed/sub dir"));
        test::writeBytes(path("mixed/zero.jpg"), QByteArray());
        test::writeBytes(path("mixed/text.jpg"), "hello");
        test::writeBytes(path("mixed/bomb.png"), test::pngHeaderClaiming(30000, 30000));
        const QByteArray jpeg = test::encode(test::imageWithMarker(131, 120, 100, 100), ".jpg");
        test::writeBytes(path("mixed/cut.jpg"), jpeg.left(jpeg.size() / 2));
        test::writeBytes(path("mixed/sub dir/Ärger mit Marker.jpg"), jpeg);
        const Run r = cli({"annotate", path("mixed"), path("nowhere.png"), "--project",
                           path("mixed.mlproj"), "--report", path("mixed.json")});
        QCOMPARE(r.code, 1);
        for (const char *name : {"zero.jpg", "text.jpg", "bomb.png", "cut.jpg", "nowhere.png"})
            QVERIFY2(r.err.contains(name), name);
        QCOMPARE(test::reportSchemaProblems(path("mixed.json")), QString());
        const QJsonObject report = readJson(path("mixed.json"));
        QCOMPARE(report.value("errors").toArray().size(), 5);
        const QJsonArray images = report.value("images").toArray();
        QCOMPARE(images.size(), 1);
        // The image as stored (relative to the report's root), and its name in the input folder.
        QCOMPARE(images[0].toObject().value("file").toString(),
                 QStringLiteral("mixed/sub dir/Ärger mit Marker.jpg"));
        QCOMPARE(images[0].toObject().value("display").toString(),
                 QStringLiteral("sub dir/Ärger mit Marker.jpg"));
        QCOMPARE(images[0].toObject().value("labels").toArray()[0].toObject().value("id").toInt(),
                 131);
    }

    // The whole image corpus through import, annotate and export on the command line: every bad
    // file is named with a clear message, every readable one is labelled and exported.
    void imageCorpusThroughAnnotateAndExport()
    {
        const QList<test::CorpusFile> corpus = test::writeImageCorpus(path("corpus"));
        const Run r = cli({"annotate", path("corpus"), "--project", path("corpus.mlproj"),
                           "--report", path("corpus.json")});
        QCOMPARE(r.code, 1);
        QCOMPARE(test::reportSchemaProblems(path("corpus.json")), QString());
        const QJsonObject report = readJson(path("corpus.json"));
        QMap<QString, QJsonObject> images;
        // By the name inside the input folder ("display" where it differs from the stored path).
        auto nameOf = [](const QJsonObject &o) {
            return o.value("display").toString(o.value("file").toString());
        };
        for (const QJsonValue &v : report.value("images").toArray())
            images.insert(nameOf(v.toObject()), v.toObject());
        QStringList errors;
        for (const QJsonValue &v : report.value("errors").toArray())
            errors << nameOf(v.toObject()) + ": " + v.toObject().value("error").toString();
        int readable = 0;
        for (const test::CorpusFile &f : corpus) {
            if (!f.readable) {
                QVERIFY2(r.err.contains(QFileInfo(f.name).fileName()),
                         qPrintable(f.name + "\n" + r.err + "\nout: " + r.out));
                const QStringList mine = errors.filter(QFileInfo(f.name).fileName());
                QCOMPARE(mine.size(), 1);
                QVERIFY2(mine[0].contains(f.errorPart), qPrintable(mine[0]));
                continue;
            }
            ++readable;
            QVERIFY2(images.contains(f.name), qPrintable(f.name));
            const QJsonArray labels = images[f.name].value("labels").toArray();
            if (f.markerId < 0) {
                QVERIFY(labels.isEmpty());
            } else {
                QCOMPARE(labels.size(), 1);
                QCOMPARE(labels[0].toObject().value("id").toInt(), f.markerId);
            }
        }
        QCOMPARE(images.size(), readable);

        // Every labelled readable frame goes into a valid dataset; the failed ones stay out.
        const Run exported =
            cli({"export", "--project", path("corpus.mlproj"), "--out", path("corpus-set"),
                 "--include", "all", "--include-flagged", "--split", "0.5,0.5,0"});
        QVERIFY2(exported.code == 0, qPrintable(exported.err + exported.out));
        int exportedImages = 0;
        for (const char *split : {"train", "val"})
            exportedImages +=
                QDir(path("corpus-set/images/") + split).entryList(QDir::Files).size();
        int withMarker = 0;
        for (const test::CorpusFile &f : corpus)
            withMarker += f.readable && f.markerId >= 0 ? 1 : 0;
        QCOMPARE(exportedImages, withMarker);
    }

    // The detector's parameters from a file: recorded in the project with the rule set's
    // version, kept by a later annotate without the option, and a bad file refused before any
    // project is touched, named with the field.
    void detectorParametersAreRecordedOrRefused()
    {
        test::writeBytes(path("params.json"), R"({"soft": {"fit": 0.83}, "cut": {"fit": 0.9}})");
        const Run r = cli({"annotate", path("demo/stills/IMG_0001.jpg"), "--project",
                           path("params.mlproj"), "--detector-params", path("params.json")});
        QVERIFY2(r.code == 0, qPrintable(r.err));
        const auto recorded = [&] {
            ProjectStore store;
            store.open(path("params.mlproj"), ProjectStore::OpenMode::ReadOnly, nullptr);
            return store.detectorRecord().value_or(QJsonObject());
        };
        QCOMPARE(recorded().value("rule_set").toInt(), kRuleSetVersion);
        QCOMPARE(recorded().value("params")["soft"]["fit"].toDouble(), 0.83);
        QCOMPARE(recorded().value("params")["soft"]["margin"].toDouble(),
                 DetectionParams().soft.margin);
        const Run again =
            cli({"annotate", path("demo/stills/IMG_0002.jpg"), "--project", path("params.mlproj")});
        QVERIFY2(again.code == 0, qPrintable(again.err));
        QCOMPARE(recorded().value("params")["cut"]["fit"].toDouble(), 0.9);

        test::writeBytes(path("bad-params.json"), R"({"soft": {"fit": 0.83, "lead": 2}})");
        const Run bad = cli({"annotate", path("demo/stills/IMG_0003.jpg"), "--project",
                             path("bad.mlproj"), "--detector-params", path("bad-params.json")});
        QCOMPARE(bad.code, 2);
        QVERIFY2(bad.err.contains(path("bad-params.json")) && bad.err.contains("soft.lead"),
                 qPrintable(bad.err));
        QVERIFY(!QFileInfo::exists(path("bad.mlproj")));

        // Options that would record parameters the frames were not annotated with.
        const Run resumed = cli({"annotate", "--project", path("params.mlproj"), "--resume",
                                 "--detector-params", path("params.json")});
        QCOMPARE(resumed.code, 2);
        QVERIFY2(resumed.err.contains("--resume"), qPrintable(resumed.err));
        const Run huge = cli({"annotate", path("demo/stills/IMG_0003.jpg"), "--project",
                              path("huge.mlproj"), "--min-side", "20000"});
        QCOMPARE(huge.code, 2);
        QVERIFY(!QFileInfo::exists(path("huge.mlproj")));

        // A record this build cannot read stops the run, named, and stays as it was.
        {
            ProjectStore store;
            QVERIFY(
                store.open(path("params.mlproj"), ProjectStore::OpenMode::OpenExisting, nullptr));
            QJsonObject record = *store.detectorRecord();
            record.insert("rule_set", kRuleSetVersion + 1);
            QVERIFY(store.setSetting("detector", QString::fromUtf8(QJsonDocument(record).toJson(
                                                     QJsonDocument::Compact))));
        }
        const Run newer =
            cli({"annotate", path("demo/stills/IMG_0004.jpg"), "--project", path("params.mlproj")});
        QCOMPARE(newer.code, 2);
        QVERIFY2(newer.err.contains(path("params.mlproj")) && newer.err.contains("newer"),
                 qPrintable(newer.err));
        QCOMPARE(recorded().value("rule_set").toInt(), kRuleSetVersion + 1);
        // A parameter file given anew replaces it.
        const Run replaced = cli({"annotate", path("demo/stills/IMG_0004.jpg"), "--project",
                                  path("params.mlproj"), "--detector-params", path("params.json")});
        QVERIFY2(replaced.code == 0, qPrintable(replaced.err));
        QCOMPARE(recorded().value("rule_set").toInt(), kRuleSetVersion);
    }

    void lockedProjectIsAClearError()
    {
        ProjectStore holder;
        QVERIFY(holder.open(path("held.mlproj"), ProjectStore::OpenMode::CreateIfMissing, nullptr));
        const Run r = cli({"annotate", path("demo/stills"), "--project", path("held.mlproj")});
        QCOMPARE(r.code, 1);
        QVERIFY2(r.err.contains("open in another process"), qPrintable(r.err));
        // Readers need no write lock: summary and report work while the holder (the window) writes.
        const Run summary = cli({"summary", "--project", path("held.mlproj")});
        QVERIFY2(summary.code == 0, qPrintable(summary.err));
        const Run report =
            cli({"report", "--project", path("held.mlproj"), "--out", path("held.json")});
        QVERIFY2(report.code == 0, qPrintable(report.err));
        holder.close();
        ProjectStore check;
        QVERIFY(check.open(path("held.mlproj"), ProjectStore::OpenMode::OpenExisting, nullptr));
        QCOMPARE(check.frameCount(), 0);
    }
};

QTEST_GUILESS_MAIN(TestCliBadInputs)
#include "tst_clibadinputs.moc"
