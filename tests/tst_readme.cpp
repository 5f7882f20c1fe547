// The README's quick start, run as written: each `markerlabel-cli` line in a fresh folder, in
// order, must exit 0 and leave what the next line reads. Two kinds of line are not run: the
// window (`markerlabel`, it waits for a person) and Ultralytics' `yolo` (not on this machine);
// `yolo export` is stood in for by the committed test model, put where Ultralytics writes its
// export. The demo holds no ROS bag, so the Foxglove line must say so there, as the README
// says; the same line is then run on a project of a bag the ROS ecosystem wrote, where it must
// write the bag's labels. The README's two opening commands must be the scripts in this tree.

#include "testsupport.h"

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>

using namespace markerlabel;

namespace {
QString readme()
{
    QFile file(QStringLiteral(MARKERLABEL_SOURCE_DIR "/README.md"));
    return file.open(QIODevice::ReadOnly) ? QString::fromUtf8(file.readAll()) : QString();
}

// The lines of the first ```sh block after `heading` (the whole file when empty), continuation
// lines joined, comments dropped.
QStringList shellBlock(const QString &text, const QString &heading)
{
    const qsizetype from = heading.isEmpty() ? 0 : text.indexOf(heading);
    if (from < 0)
        return {};
    const qsizetype start = text.indexOf(QLatin1String("```sh\n"), from);
    const qsizetype end = text.indexOf(QLatin1String("\n```"), start + 6);
    if (start < 0 || end < 0)
        return {};
    QStringList commands;
    QString pending;
    for (QString line : text.mid(start + 6, end - start - 6).split(u'\n')) {
        const qsizetype comment = line.indexOf(QRegularExpression(QStringLiteral("\\s#\\s")));
        if (comment >= 0)
            line.truncate(comment);
        line = line.trimmed();
        const bool continued = line.endsWith(u'\\');
        pending += u' ' + (continued ? line.chopped(1) : line);
        if (!continued) {
            if (!pending.trimmed().isEmpty())
                commands << pending.trimmed();
            pending.clear();
        }
    }
    return commands;
}
} // namespace

class TestReadme : public QObject
{
    Q_OBJECT

    // The README's Foxglove line, its project swapped for one of a ROS 2 bag (its markers are
    // DICT_6X6_250, so it cannot join the demo's RCLL project).
    void foxgloveLineWritesABagsLabels(QStringList args)
    {
        if (test::rosbagsDir().isEmpty()) {
            QVERIFY(!qEnvironmentVariableIsSet("CI"));
            return;
        }
        const test::CliRun annotated = test::runCli(
            {QStringLiteral("annotate"), test::rosbagsDir() + QStringLiteral("/r2_mcap_bgr8_zstd"),
             QStringLiteral("--dictionary"), QStringLiteral("DICT_6X6_250"),
             QStringLiteral("--project"), QStringLiteral("bag.mlproj")});
        QVERIFY2(annotated.code == 0, qPrintable(annotated.err));
        const qsizetype project = args.indexOf(QLatin1String("--project"));
        QVERIFY(project >= 0);
        args[project + 1] = QStringLiteral("bag.mlproj");
        const test::CliRun result = test::runCli(args, 300000);
        QVERIFY2(result.code == 0, qPrintable(args.join(u' ') + u'\n' + result.err));
        const qsizetype out = args.indexOf(QLatin1String("--out"));
        QVERIFY(out >= 0);
        const QStringList written =
            test::filesUnder(args.value(out + 1)).filter(QStringLiteral(".markerlabel.mcap"));
        QCOMPARE(written.size(), 1);
    }

private slots:
    void opensWithTheTwoScripts()
    {
        const QStringList commands = shellBlock(readme(), {});
        QCOMPARE(commands.size(), 2);
        for (const QString &command : commands) {
            const QString script = QProcess::splitCommand(command).value(0);
            QVERIFY2(QFileInfo(QStringLiteral(MARKERLABEL_SOURCE_DIR "/") + script).isExecutable(),
                     qPrintable(script));
        }
    }

    void quickStartRunsAsWritten()
    {
        const QStringList commands = shellBlock(readme(), QStringLiteral("## Quick start"));
        QVERIFY(commands.size() >= 8);
        QTemporaryDir dir;
        const QString before = QDir::currentPath();
        QVERIFY(QDir::setCurrent(dir.path()));
        auto restore = qScopeGuard([&] { QDir::setCurrent(before); });
        int run = 0;
        for (const QString &command : commands) {
            QStringList args = QProcess::splitCommand(command);
            const QString program = args.takeFirst();
            if (program == QLatin1String("markerlabel")) {
                QVERIFY2(QFileInfo::exists(args.value(0)), qPrintable(command));
                continue;
            }
            if (program == QLatin1String("yolo")) {
                if (args.value(0) == QLatin1String("export")) {
                    QVERIFY(QDir().mkpath(QStringLiteral("runs/detect/train/weights")));
                    QVERIFY(QFile::copy(
                        QStringLiteral(MARKERLABEL_TEST_DATA "/assist/marker_detector.onnx"),
                        QStringLiteral("runs/detect/train/weights/best.onnx")));
                }
                continue;
            }
            QCOMPARE(program, QStringLiteral("markerlabel-cli"));
            const test::CliRun result = test::runCli(args, 300000);
            if (args.contains(QLatin1String("foxglove"))) {
                QVERIFY2(result.code != 0 && result.err.contains(QLatin1String("no frame "
                                                                               "of a ROS bag")),
                         qPrintable(command + u'\n' + result.err));
                foxgloveLineWritesABagsLabels(args);
                if (QTest::currentTestFailed())
                    return;
                ++run;
                continue;
            }
            QVERIFY2(result.code == 0, qPrintable(command + u'\n' + result.err));
            ++run;
        }
        QVERIFY(run >= 6);
        QVERIFY(QFileInfo::exists(QStringLiteral("datasets/rcll/data.yaml")));
        QVERIFY(QFileInfo::exists(QStringLiteral("eval/sweep.csv")));
        QVERIFY(QFileInfo::exists(QStringLiteral("report.json")));
        QCOMPARE(test::reportSchemaProblems(QStringLiteral("report.json")), QString());
        // The demo line's promise.
        const QString demoLine = readme().section(QStringLiteral("markerlabel-cli demo demo/"), 1);
        QVERIFY(demoLine.section(u'\n', 0, 0).contains(QLatin1String("76 frames")));
        QCOMPARE(test::filesUnder(QStringLiteral("demo")).filter(QStringLiteral(".jpg")).size(),
                 76);
    }
};

QTEST_GUILESS_MAIN(TestReadme)
#include "tst_readme.moc"
