#pragma once

// What the bag import tests share: the bags the ROS ecosystem wrote (../shared/rosbags) and their
// ground truth, the byte offsets of an MCAP's chunks and summary (to damage them), and imports
// into fresh projects.

#include "bag/decompress.h"
#include "detection/arucoadapter.h"
#include "detection/framedetector.h"
#include "jobs/annotatepipeline.h"
#include "jobs/importjob.h"
#include "testsupport.h"
#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QTemporaryDir>
#include <QTest>
#include <lz4frame.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <zstd.h>

namespace markerlabel::test {

inline QJsonObject bagTruth(const QString &name)
{
    QFile file(test::rosbagsDir() + QStringLiteral("/ground_truth.json"));
    if (!file.open(QIODevice::ReadOnly))
        return {};
    return QJsonDocument::fromJson(file.readAll())
        .object()
        .value("bags")
        .toObject()
        .value(name)
        .toObject();
}

inline QString bagPath(const QString &name)
{
    return test::rosbagsDir() + u'/' + bagTruth(name).value("path").toString();
}

inline QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

inline QByteArray sha1(const QByteArray &bytes)
{
    return QCryptographicHash::hash(bytes, QCryptographicHash::Sha1).toHex();
}

inline QByteArray bgr8Hash(const QString &file)
{
    cv::Mat image = cv::imread(file.toStdString(), cv::IMREAD_UNCHANGED);
    if (image.depth() == CV_16U) {
        cv::Mat narrow;
        image.convertTo(narrow, CV_8U, 1.0 / 256.0, -0.5); // >> 8 (values are gray8 * 257)
        image = narrow;
    }
    if (image.channels() == 1)
        cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
    image = image.clone();
    return sha1(QByteArray(reinterpret_cast<const char *>(image.data),
                           qsizetype(image.total() * image.elemSize())));
}

// The byte offsets of an MCAP file's top-level chunk records (magic, then records).
inline QList<qsizetype> chunkOffsets(const QByteArray &mcap)
{
    QList<qsizetype> chunks;
    qsizetype pos = 8;
    while (pos + 9 <= mcap.size()) {
        const quint8 opcode = quint8(mcap[pos]);
        quint64 length = 0;
        memcpy(&length, mcap.constData() + pos + 1, 8);
        if (opcode == 0x06)
            chunks << pos;
        if (opcode == 0x0F || opcode == 0x02)
            break;
        pos += 9 + qsizetype(length);
    }
    return chunks;
}

// Switches every chunk's CRC check off, so a test can change a chunk's bytes.
inline void clearChunkCrcs(QByteArray &mcap)
{
    for (const qsizetype chunk : chunkOffsets(mcap))
        memset(mcap.data() + chunk + 9 + 24, 0, 4);
}

// Where the summary starts (the footer's first field), i.e. just after the DataEnd record.
inline qsizetype summaryStart(const QByteArray &mcap)
{
    quint64 start = 0;
    memcpy(&start, mcap.constData() + mcap.size() - 8 - 20, 8);
    return qsizetype(start);
}

class BagImporterFixture
{
protected:
    QTemporaryDir m_dir;
    int m_project = 0;

    QString newProjectPath()
    {
        return m_dir.filePath(QStringLiteral("p%1.mlproj").arg(++m_project));
    }

    ImportOutcome importInto(ProjectStore &store, const QStringList &inputs,
                             ImportOptions options = {})
    {
        ImportJob job(&store, inputs, options);
        if (!test::runToEnd(job))
            return {};
        return job.outcome();
    }

    ImportResult importOnly(const QStringList &inputs, ImportOptions options = {})
    {
        options.framesDir = m_dir.filePath(QStringLiteral("frames%1").arg(++m_project));
        return Importer(options).collect(inputs);
    }

    void setUpOnce()
    {
        QVERIFY(m_dir.isValid());
        MARKERLABEL_REQUIRE_ROSBAGS();
    }
};

} // namespace markerlabel::test
