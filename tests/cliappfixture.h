#pragma once

// What the CLI's tests share: the demo set of seed 3 rendered once, the CLI run as a process.

#include "project/projectstore.h"
#include "testsupport.h"
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRandomGenerator>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QTest>
#include <sys/resource.h>

namespace markerlabel::test {

using Run = test::CliRun;

inline Run cli(const QStringList &args, int timeoutMs = 120000)
{
    return test::runCli(args, timeoutMs);
}

inline QJsonObject readJson(const QString &path)
{
    QFile f(path);
    f.open(QIODevice::ReadOnly);
    return QJsonDocument::fromJson(f.readAll()).object();
}

class CliAppFixture
{
protected:
    QTemporaryDir m_dir;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    QStringList m_uninterruptedExportFiles; // exportKilledAtEachFileSystemStep's reference

    void setUpOnce()
    {
        QVERIFY(m_dir.isValid());
        const Run demo = cli({"demo", path("demo"), "--seed", "3"});
        QCOMPARE(demo.code, 0);
        QVERIFY(QFile::exists(path("demo/ground_truth.json")));
    }
};

} // namespace markerlabel::test
