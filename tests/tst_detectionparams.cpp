// The detector's one parameter set: every field round-trips through JSON, every field and every
// rule family switched off changes the detector record a project keeps, bad files are refused
// with the file and the field named, and switching a family off changes what the detector does.
#include "demo/demogenerator.h"
#include "detection/detectorconfig.h"
#include "detection/framedetector.h"
#include "testsupport.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <QTest>

#include <sys/stat.h>

using namespace markerlabel;

namespace {
// Every (group, field) of the parameters' JSON, with its default.
QList<std::tuple<QString, QString, QJsonValue>> allFields()
{
    QList<std::tuple<QString, QString, QJsonValue>> fields;
    const QJsonObject json = DetectionParams().toJson();
    for (const QString &group : json.keys()) {
        const QJsonObject fieldsOfGroup = json.value(group).toObject();
        for (const QString &field : fieldsOfGroup.keys())
            fields.append({group, field, fieldsOfGroup.value(field)});
    }
    return fields;
}

// `json` with one field set to `value`.
QJsonObject withField(QJsonObject json, const QString &group, const QString &field,
                      const QJsonValue &value)
{
    QJsonObject g = json.value(group).toObject();
    g.insert(field, value);
    json.insert(group, g);
    return json;
}

// A value of the field other than its default, within its range: a little less for a fraction
// of one, one less (or more) for a count.
QJsonValue otherValue(const QJsonValue &value)
{
    const double v = value.toDouble();
    if (v == std::floor(v) && v >= 2)
        return v - 1;
    if (v == std::floor(v))
        return v + 1;
    return v * 0.9;
}
} // namespace

class TestDetectionParams : public QObject
{
    Q_OBJECT
private slots:
    void everyFieldRoundTripsAndChangesTheRecord()
    {
        const QList<std::tuple<QString, QString, QJsonValue>> fields = allFields();
        QVERIFY(fields.size() >= 50); // every tuned value of the stages
        DetectorConfig defaults;
        defaults.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        const QJsonObject defaultRecord = defaults.toJson();
        QCOMPARE(defaultRecord.value("rule_set").toInt(), kRuleSetVersion);
        QSet<QByteArray> records{QJsonDocument(defaultRecord).toJson()};
        for (const auto &[group, field, value] : fields) {
            const QJsonObject json =
                withField(DetectionParams().toJson(), group, field, otherValue(value));
            QString error;
            const std::optional<DetectionParams> params = DetectionParams::fromJson(json, &error);
            QVERIFY2(params, qPrintable(group + '.' + field + ": " + error));
            QCOMPARE(params->toJson(), json);
            QVERIFY2(!(*params == DetectionParams()), qPrintable(group + '.' + field));
            // Stored in the project: a changed field is another record, read back the same.
            DetectorConfig changed = defaults;
            changed.params = *params;
            const QJsonObject record = changed.toJson();
            QVERIFY2(!records.contains(QJsonDocument(record).toJson()),
                     qPrintable(group + '.' + field));
            records.insert(QJsonDocument(record).toJson());
            const std::optional<DetectorConfig> back = DetectorConfig::fromJson(record, &error);
            QVERIFY2(back, qPrintable(error));
            QCOMPARE(back->params.toJson(), json);
        }
        for (const RuleFamily &family : ruleFamilies()) {
            DetectorConfig without = defaults;
            without.params.off << QLatin1String(family.name);
            const QByteArray record = QJsonDocument(without.toJson()).toJson();
            QVERIFY2(!records.contains(record), family.name);
            records.insert(record);
            QCOMPARE(DetectorConfig::fromJson(without.toJson())->params.off,
                     QStringList{QLatin1String(family.name)});
        }
    }

    // docs/detection.md's parameter table is the field table, as `detection_eval --params-table`
    // prints it: every field with its default, unit, range and reason.
    void theDocsTableIsTheFieldTable()
    {
        QFile page(QStringLiteral(MARKERLABEL_SOURCE_DIR "/docs/detection.md"));
        QVERIFY(page.open(QIODevice::ReadOnly));
        const QString text = QString::fromUtf8(page.readAll());
        for (const QString &line : DetectionParams::fieldTable())
            QVERIFY2(text.contains(line + u'\n'),
                     qPrintable(line + "\nis not in docs/detection.md: paste the table of "
                                       "detection_eval --params-table"));
        QCOMPARE(DetectionParams::fieldTable().size(), allFields().size());
    }

    // The three settings a person sets in the window are in the record's top level as well,
    // where report readers find them, and a record written before the parameters were recorded
    // takes them from there.
    void theWindowsSettingsAreInTheTopLevel()
    {
        DetectorConfig config;
        config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        config.params.plain.minMarkerSide = 31;
        config.params.gate.lowSharpness = 45.5;
        config.params.flags.borderMargin = 3;
        const QJsonObject record = config.toJson();
        QCOMPARE(record.value("min_marker_side").toInt(), 31);
        QCOMPARE(record.value("low_sharpness").toDouble(), 45.5);
        QCOMPARE(record.value("border_margin").toInt(), 3);
        QJsonObject old = record;
        old.remove("params");
        old.remove("rule_set");
        const std::optional<DetectorConfig> back = DetectorConfig::fromJson(old);
        QVERIFY(back);
        QCOMPARE(back->params.plain.minMarkerSide, 31);
        QCOMPARE(back->params.gate.lowSharpness, 45.5);
        QCOMPARE(back->params.flags.borderMargin, 3);
        QCOMPARE(back->params.soft.fit, DetectionParams().soft.fit);
    }

    // A record this build cannot trust is refused, not read as defaults: a newer rule set,
    // parameters that are no object, top-level settings out of their range.
    void anUntrustworthyRecordIsRefused_data()
    {
        QTest::addColumn<QString>("key");
        QTest::addColumn<QJsonValue>("value");
        QTest::addColumn<bool>("dropParams");
        QTest::addColumn<QString>("named");
        QTest::newRow("a newer rule set")
            << "rule_set" << QJsonValue(kRuleSetVersion + 1) << false << "newer";
        QTest::newRow("parameters as text")
            << "params" << QJsonValue("soft") << false << "not an object";
        QTest::newRow("parameters as null")
            << "params" << QJsonValue(QJsonValue::Null) << false << "not an object";
        QTest::newRow("an old record's side of 0")
            << "min_marker_side" << QJsonValue(0) << true << "plain.min_marker_side";
        QTest::newRow("an old record's side of 20000")
            << "min_marker_side" << QJsonValue(20000) << true << "plain.min_marker_side";
    }
    void anUntrustworthyRecordIsRefused()
    {
        QFETCH(QString, key);
        QFETCH(QJsonValue, value);
        QFETCH(bool, dropParams);
        QFETCH(QString, named);
        DetectorConfig config;
        config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        QJsonObject record = config.toJson();
        if (dropParams) {
            record.remove("params");
            record.remove("rule_set");
        }
        record.insert(key, value);
        QString error;
        QVERIFY(!DetectorConfig::fromJson(record, &error));
        QVERIFY2(error.contains(named), qPrintable(error));
    }

    void badParametersAreRefusedByName_data()
    {
        QTest::addColumn<QByteArray>("json");
        QTest::addColumn<QString>("named"); // what the error must name
        QTest::newRow("unknown group") << QByteArray(R"({"sof": {"fit": 0.8}})") << "sof";
        QTest::newRow("unknown field") << QByteArray(R"({"soft": {"fitt": 0.8}})") << "soft.fitt";
        QTest::newRow("text for a number")
            << QByteArray(R"({"soft": {"fit": "0.8"}})") << "soft.fit";
        QTest::newRow("out of range")
            << QByteArray(R"({"soft": {"border": 1.5}})") << "soft.border";
        QTest::newRow("fraction for a count")
            << QByteArray(R"({"soft": {"squares_per_place": 2.5}})") << "soft.squares_per_place";
        QTest::newRow("negative size")
            << QByteArray(R"({"plain": {"min_marker_side": -3}})") << "plain.min_marker_side";
        QTest::newRow("a group that is no object") << QByteArray(R"({"cut": 3})") << "cut";
        // A streak search past the image's size never ends; one place per overlap of 1.0 keeps
        // every read apart (duplicate labels).
        QTest::newRow("an endless streak search")
            << QByteArray(R"({"restoration": {"longest_streak": 6e8}})")
            << "restoration.longest_streak";
        QTest::newRow("shortest streak above the longest")
            << QByteArray(R"({"restoration": {"shortest_streak": 40, "longest_streak": 30}})")
            << "shortest_streak";
        QTest::newRow("one place per perfect overlap")
            << QByteArray(R"({"plain": {"same_place_iou": 1.0}})") << "plain.same_place_iou";
        QTest::newRow("unknown family") << QByteArray(R"({"off": ["deblur"]})") << "deblur";
        QTest::newRow("families not a list") << QByteArray(R"({"off": "restoration"})") << "off";
    }
    void badParametersAreRefusedByName()
    {
        QFETCH(QByteArray, json);
        QFETCH(QString, named);
        QTemporaryDir dir;
        const QString file = dir.filePath("params.json");
        test::writeBytes(file, json);
        QString error;
        QVERIFY(!DetectionParams::fromFile(file, &error));
        QVERIFY2(error.startsWith(file) && error.contains(named), qPrintable(error));
        // And in a project's record: the record is refused, not half read.
        DetectorConfig config;
        config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        QJsonObject record = config.toJson();
        record.insert("params", QJsonDocument::fromJson(json).object());
        QVERIFY(!DetectorConfig::fromJson(record, &error));
        QVERIFY2(error.contains(named), qPrintable(error));
    }

    void aFileThatIsNoParameterSetIsNamed_data()
    {
        QTest::addColumn<QByteArray>("content");
        QTest::addColumn<QString>("named");
        QTest::newRow("syntax error on line 3")
            << QByteArray("{\n \"soft\": {\n  \"fit\": 0.8,,\n }\n}") << ":3:";
        QTest::newRow("a list") << QByteArray("[1, 2]") << "not a JSON object";
        QTest::newRow("empty") << QByteArray() << ":1:";
    }
    void aFileThatIsNoParameterSetIsNamed()
    {
        QFETCH(QByteArray, content);
        QFETCH(QString, named);
        QTemporaryDir dir;
        const QString file = dir.filePath("params.json");
        test::writeBytes(file, content);
        QString error;
        QVERIFY(!DetectionParams::fromFile(file, &error));
        QVERIFY2(error.startsWith(file) && error.contains(named), qPrintable(error));
    }

    void aFifoOrAMissingFileIsRefused()
    {
        QTemporaryDir dir;
        const QString fifo = dir.filePath("params.json");
        QCOMPARE(::mkfifo(QFile::encodeName(fifo).constData(), 0600), 0);
        QString error;
        QVERIFY(!DetectionParams::fromFile(fifo, &error)); // returns: no wait for a writer
        QVERIFY2(error.startsWith(fifo), qPrintable(error));
        QVERIFY(!DetectionParams::fromFile(dir.filePath("missing.json"), &error));
        QVERIFY2(error.contains("missing.json"), qPrintable(error));
    }

    // Switching a family off is what the ablation table measures: it must change what the
    // detector decides where the family matters. Demo frames where each family makes labels or
    // flags.
    void aFamilySwitchedOffChangesTheDetection_data()
    {
        QTest::addColumn<QString>("family");
        QTest::addColumn<QString>("condition");
        QTest::newRow("restoration on motion blur") << rule::Restoration << "motion";
        QTest::newRow("soft labels on motion blur") << rule::SoftLabels << "motion";
        // A hint at a place keeps the place's next squares from being tried: without hints,
        // two more markers of this set are read (and the place is not flagged).
        QTest::newRow("soft hints") << rule::SoftHints << "";
    }
    void aFamilySwitchedOffChangesTheDetection()
    {
        QFETCH(QString, family);
        QFETCH(QString, condition);
        QString error;
        if (m_demo.isEmpty()) {
            DemoOptions options;
            options.seed = 1;
            m_demo = DemoGenerator::generate(m_dir.path(), options, &error);
            QVERIFY2(!m_demo.isEmpty(), qPrintable(error));
        }
        DetectorConfig config;
        config.markers = *MarkerSet::preset(QStringLiteral("rcll"));
        const std::unique_ptr<FrameDetector> all = FrameDetector::create(config, &error);
        config.params.off << family;
        const std::unique_ptr<FrameDetector> without = FrameDetector::create(config, &error);
        QVERIFY(all && without);
        int changed = 0, looked = 0;
        for (const DemoFrame &f : m_demo) {
            if (!condition.isEmpty() && f.condition != condition)
                continue;
            ++looked;
            const QString path = QDir(m_dir.path()).filePath(f.file);
            const FrameDetection a = all->detectFile(0, path), b = without->detectFile(0, path);
            changed += a.labels.size() != b.labels.size() || a.flags != b.flags ||
                       a.hints.size() != b.hints.size();
        }
        QVERIFY(looked > 0);
        QVERIFY2(changed > 0, qPrintable(QString("%1 of %2").arg(changed).arg(looked)));
    }

private:
    QTemporaryDir m_dir;
    QList<DemoFrame> m_demo; // demo seed 1, rendered once
};

QTEST_GUILESS_MAIN(TestDetectionParams)
#include "tst_detectionparams.moc"
