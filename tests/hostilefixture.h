#pragma once

// What the hostile-input tests share: camera frames no other call gives, recordings of them,
// a project's frames read with plain SQL (any schema version, so the same checks run against an
// older build's projects), and a shell for arguments Qt cannot pass.

#include "bagwriter.h"
#include "testsupport.h"

#include "files/contenthash.h"

#include <QDir>
#include <QFileInfo>
#include <QProcess>
#include <QSet>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>

#include <opencv2/core.hpp>

namespace markerlabel::test {

inline constexpr qint64 kStart = 1'700'000'000'000'000'000LL;
inline constexpr qint64 kStep = 100'000'000; // 10 frames a second

// A camera frame: markers 101 and 102 at a place that moves with `i`, and noise of `seed`, so no
// two frames (of any recording) share their bytes.
inline QByteArray cameraFrame(int i, int seed, const char *extension = ".jpg")
{
    cv::Mat image = imageWithMarker(101, 90, 60 + 7 * (i % 20), 80, 640, 360);
    imageWithMarker(102, 90, 380, 150 + 3 * (i % 20), 640, 360)(cv::Rect(330, 100, 300, 250))
        .copyTo(image(cv::Rect(330, 100, 300, 250)));
    cv::Mat noise(image.size(), CV_8U);
    cv::RNG rng(uint64(seed * 1000 + i));
    rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
    image += noise;
    return encode(image, extension);
}

inline QList<BagMessage>
recording(const QList<qint64> &times, int seed,
          const QString &topic = QStringLiteral("/camera/image_raw/compressed"))
{
    QList<BagMessage> messages;
    for (int i = 0; i < times.size(); ++i)
        messages.append({topic, QStringLiteral("sensor_msgs/msg/CompressedImage"), times[i],
                         cdrCompressedImage(times[i], cameraFrame(i, seed))});
    return messages;
}

inline QSet<QByteArray> hashesOf(const QList<BagMessage> &messages)
{
    QSet<QByteArray> hashes;
    for (const BagMessage &m : messages)
        hashes.insert(contentHash(m.data.mid(m.data.indexOf("\xff\xd8\xff"))));
    return hashes;
}

// A project's frames read with plain SQL (any schema version: the same checks run against
// projects older builds wrote).
struct StoredFrames {
    QStringList paths;        // absolute
    QList<QByteArray> hashes; // of each frame's file as it is now
    qsizetype size() const { return paths.size(); }
    QSet<QByteArray> distinct() const { return {hashes.cbegin(), hashes.cend()}; }
};

inline StoredFrames storedFrames(const QString &project)
{
    StoredFrames stored;
    if (!QFileInfo::exists(project))
        return stored;
    {
        QSqlDatabase db = QSqlDatabase::addDatabase("QSQLITE", "frames-of");
        db.setDatabaseName(project);
        db.setConnectOptions("QSQLITE_OPEN_READONLY");
        QSqlQuery q(db);
        if (db.open() && q.exec("SELECT path FROM frames ORDER BY id"))
            while (q.next()) {
                const QString path = QDir::cleanPath(
                    QFileInfo(project).absoluteDir().absoluteFilePath(q.value(0).toString()));
                QString ignored;
                stored.paths << path;
                stored.hashes << fileContentHash(path, &ignored).value_or("gone");
            }
    }
    QSqlDatabase::removeDatabase("frames-of");
    return stored;
}

// Runs a command line through the shell, for arguments Qt cannot pass (bytes that are not UTF-8).
inline CliRun shell(const QString &command, const QString &dir)
{
    QProcess p;
    p.setWorkingDirectory(dir);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("CLI"), QStringLiteral(MARKERLABEL_CLI));
    p.setProcessEnvironment(env);
    p.start(QStringLiteral("/bin/sh"), {QStringLiteral("-c"), command});
    if (!p.waitForFinished(120000)) {
        p.kill();
        p.waitForFinished();
        return {-2, {}, QStringLiteral("timed out")};
    }
    return {p.exitCode(), QString::fromUtf8(p.readAllStandardOutput()),
            QString::fromUtf8(p.readAllStandardError())};
}

// A new folder per case inside one temporary folder, named after the case.
class FreshFolders
{
protected:
    QTemporaryDir m_dir;
    int m_n = 0;

    QString fresh(const QString &name)
    {
        const QString path = m_dir.filePath(QStringLiteral("%1-%2").arg(m_n++).arg(name));
        QDir().mkpath(path);
        return path;
    }
};

} // namespace markerlabel::test
