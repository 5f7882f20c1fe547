// markerlabel-cli's usage: errors exit with 2 and say what to do, --help and --version, every
// command's help and the manual page made from them.
#include "cliappfixture.h"

#include <QFile>

using namespace markerlabel;
using namespace markerlabel::test;

class TestCliUsage : public QObject, protected CliAppFixture
{
    Q_OBJECT
private slots:
    void initTestCase() { setUpOnce(); }

    void usageErrorsExitWithTwo_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("no command") << QStringList{} << "Usage";
        QTest::newRow("unknown command") << QStringList{"frobnicate"} << "unknown command";
        QTest::newRow("unknown option")
            << QStringList{"annotate", "x", "--project", "p", "--bogus"} << "bogus";
        QTest::newRow("no project") << QStringList{"annotate", "x"} << "--project";
        QTest::newRow("no input") << QStringList{"annotate", "--project", "p.mlproj"} << "INPUT";
        QTest::newRow("bad ids") << QStringList{"annotate", "x", "--project", "p", "--ids", "5-1"}
                                 << "backwards";
        QTest::newRow("ids the dictionary lacks")
            << QStringList{"annotate", "x",     "--project",    "p",
                           "--ids",    "0-300", "--dictionary", "DICT_6X6_250"}
            << "DICT_6X6_250 has the IDs 0-249; 250 is none of them";
        QTest::newRow("bad preset")
            << QStringList{"annotate", "x", "--project", "p", "--preset", "nope"}
            << "unknown preset";
        QTest::newRow("preset and ids")
            << QStringList{"annotate", "x", "--project", "p", "--preset", "rcll", "--ids", "1"}
            << "exclude";
        QTest::newRow("bad dictionary")
            << QStringList{"annotate", "x", "--project", "p", "--dictionary", "DICT_1X1"}
            << "DICT_1X1";
        QTest::newRow("bad jobs") << QStringList{"annotate", "x", "--project", "p", "--jobs", "0"}
                                  << "--jobs";
        QTest::newRow("report without out") << QStringList{"report", "--project", "p"} << "--out";
        QTest::newRow("demo without dir") << QStringList{"demo"} << "DIR";
        QTest::newRow("shard zero")
            << QStringList{"annotate", "x", "--project", "p", "--shard", "0/4"} << "1 <= i <= n";
        QTest::newRow("shard past count")
            << QStringList{"annotate", "x", "--project", "p", "--shard", "5/4"} << "1 <= i <= n";
        QTest::newRow("shard not a fraction")
            << QStringList{"annotate", "x", "--project", "p", "--shard", "2"} << "not a shard";
        QTest::newRow("merge without project") << QStringList{"merge", "a.mlproj"} << "--project";
        QTest::newRow("merge without parts")
            << QStringList{"merge", "--project", "p.mlproj"} << "PART";
        QTest::newRow("assist without model")
            << QStringList{"assist", "--project", "p.mlproj"} << "--model";
        QTest::newRow("assist bad frames")
            << QStringList{"assist", "--project", "p", "--model", "m.onnx", "--frames", "some"}
            << "flagged, unlabelled or all";
        QTest::newRow("assist bad confidence")
            << QStringList{"assist", "--project", "p", "--model", "m.onnx", "--conf", "1.5"}
            << "--conf";
        QTest::newRow("bag start not seconds")
            << QStringList{"annotate", "b.mcap", "--project", "p", "--start", "soon"} << "--start";
        QTest::newRow("bag end before start")
            << QStringList{"annotate", "b.mcap", "--project", "p", "--start", "5", "--end", "2"}
            << "--end";
        QTest::newRow("bag-info without bag") << QStringList{"bag-info"} << "BAG";
    }
    void usageErrorsExitWithTwo()
    {
        QFETCH(QStringList, args);
        QFETCH(QString, messagePart);
        const Run r = cli(args);
        QCOMPARE(r.code, 2);
        QVERIFY2(r.err.contains(messagePart), qPrintable(r.err));
    }

    void helpAndVersion()
    {
        const Run help = cli({"--help"});
        QCOMPARE(help.code, 0);
        for (const char *command : {"annotate", "report", "demo"})
            QVERIFY(help.out.contains(command));
        const Run annotateHelp = cli({"annotate", "--help"});
        QCOMPARE(annotateHelp.code, 0);
        for (const char *option :
             {"--project", "--dictionary", "--preset", "--ids", "--jobs", "--report", "--resume"})
            QVERIFY2(annotateHelp.out.contains(option), option);
        const Run version = cli({"--version"});
        QCOMPARE(version.code, 0);
        QVERIFY(version.out.contains("OpenCV"));
    }

    // Every command has help that names it, `help COMMAND` is the same, and the manual page holds
    // every option of every command (it is made from these texts).
    void commandHelpAndManPage_data()
    {
        QTest::addColumn<QString>("command");
        for (const char *c : {"annotate", "bag-info", "report", "summary", "merge", "export",
                              "import-yolo", "sweep", "assist", "demo"})
            QTest::newRow(c) << QString::fromLatin1(c);
    }
    void commandHelpAndManPage()
    {
        QFETCH(QString, command);
        const Run help = cli({command, "--help"});
        QCOMPARE(help.code, 0);
        QVERIFY2(
            help.out.startsWith(QStringLiteral("Usage: markerlabel-cli %1 [options]").arg(command)),
            qPrintable(help.out));
        QVERIFY(cli({"--help"}).out.contains(QStringLiteral("  %1 ").arg(command)));
        QCOMPARE(cli({"help", command}).out, help.out);
        const Run man = cli({"man"});
        QCOMPARE(man.code, 0);
        QVERIFY(man.out.startsWith(".TH MARKERLABEL\\-CLI 1"));
        QVERIFY(
            man.out.contains(QStringLiteral(".SS %1\n").arg(QString(command).replace('-', "\\-"))));
        const QRegularExpression option(QStringLiteral("^  (?:-\\w, )?(--[\\w-]+)"),
                                        QRegularExpression::MultilineOption);
        int options = 0;
        for (auto it = option.globalMatch(help.out); it.hasNext(); ++options) {
            const QString name = it.next().captured(1);
            QVERIFY2(man.out.contains(QString(name).replace('-', "\\-")),
                     qPrintable(command + ' ' + name));
        }
        QVERIFY(options >= (command == "bag-info" ? 1 : 2)); // bag-info has only --help
        // docs/cli.md's option reference is this help, as printed
        // (scripts/update-cli-reference.sh writes it).
        QFile page(QStringLiteral(MARKERLABEL_SOURCE_DIR "/docs/cli.md"));
        QVERIFY(page.open(QIODevice::ReadOnly));
        QVERIFY2(
            QString::fromUtf8(page.readAll())
                .contains(QStringLiteral("### %1\n\n```text\n%2```").arg(command, help.out)),
            qPrintable(command + ": docs/cli.md differs; run scripts/update-cli-reference.sh"));
    }

    void exportUsageErrors_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::newRow("bad format")
            << QStringList{"export", "--project", "p", "--out", "o", "--format", "seg"};
        QTest::newRow("bad split")
            << QStringList{"export", "--project", "p", "--out", "o", "--split", "1,0"};
        QTest::newRow("zero val") << QStringList{"export", "--project", "p",    "--out",
                                                 "o",      "--split",   "1,0,1"};
        QTest::newRow("split and per-class") << QStringList{
            "export", "--project", "p", "--out", "o", "--split", "1,1,1", "--per-class", "paper"};
        QTest::newRow("bad include")
            << QStringList{"export", "--project", "p", "--out", "o", "--include", "some"};
        QTest::newRow("bad link") << QStringList{"export", "--project", "p",   "--out",
                                                 "o",      "--link",    "move"};
        QTest::newRow("bad negatives")
            << QStringList{"export", "--project", "p", "--out", "o", "--negatives", "2"};
        QTest::newRow("no out") << QStringList{"export", "--project", "p"};
        QTest::newRow("bad range")
            << QStringList{"export", "--project", "p", "--out", "o", "--augment-ranges", "glow=2"};
        QTest::newRow("import without project") << QStringList{"import-yolo", "dir"};
    }
    void exportUsageErrors()
    {
        QFETCH(QStringList, args);
        QCOMPARE(cli(args).code, 2);
    }
};

QTEST_GUILESS_MAIN(TestCliUsage)
#include "tst_cliusage.moc"
