#pragma once

// What the data-loss attacks share: the demo set annotated into a project and exported once
// (the clean dataset every attack compares with), the CLI, links that must be made.

#include "files/outputfolder.h"
#include "project/projectstore.h"
#include "testsupport.h"
#include <QCryptographicHash>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QScopeGuard>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>
#include <csignal>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <sys/stat.h>
#include <unistd.h>

namespace markerlabel::test {

using Run = test::CliRun;
inline Run cli(const QStringList &args, int timeoutMs = 120000)
{
    return test::runCli(args, timeoutMs);
}

inline QString mustLink(const QString &target, const QString &link)
{
    QFile::remove(link);
    if (::symlink(QFile::encodeName(target).constData(), QFile::encodeName(link).constData()) != 0)
        qFatal("symlink %s", qPrintable(link));
    return link;
}

inline void writeVideo(const QString &path, int frames, int seed)
{
    QDir().mkpath(QFileInfo(path).absolutePath());
    cv::VideoWriter writer(path.toStdString(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                           cv::Size(160, 120));
    for (int i = 0; i < frames; ++i)
        writer.write(
            cv::Mat(120, 160, CV_8UC3, cv::Scalar((seed * 80 + i * 5) % 256, seed * 60 % 256, 40)));
}

class DataLossFixture
{
protected:
    QTemporaryDir m_dir;
    QString path(const QString &name) const { return m_dir.filePath(name); }
    QStringList exportArgs(const QString &project, const QString &out) const
    {
        return {"export", "--project",         project,  "--out", out, "--include",
                "all",    "--include-flagged", "--seed", "4"};
    }

    void setUpOnce()
    {
        QVERIFY(m_dir.isValid());
        QCOMPARE(cli({"demo", path("demo"), "--seed", "1"}).code, 0);
        const Run annotated =
            cli({"annotate", path("demo"), "--project", path("a.mlproj"), "--preset", "rcll"});
        QVERIFY2(annotated.code == 0, qPrintable(annotated.err));
        const Run exported = cli(exportArgs(path("a.mlproj"), path("clean")));
        QVERIFY2(exported.code == 0, qPrintable(exported.err));
    }
};

} // namespace markerlabel::test
