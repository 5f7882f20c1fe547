#include "export/exportmanifest.h"

#include "export/yoloformat.h"
#include "files/regularfile.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSet>

namespace markerlabel {

namespace {
// A planned file counts as the export's if its status changed after the export started; file
// system clocks are coarser than the wall clock, hence the margin.
constexpr qint64 kClockMarginNs = 2'000'000'000LL;

QString identityText(const ManifestFile &f)
{
    return QStringLiteral("%1:%2").arg(f.size).arg(f.mtimeNs);
}
} // namespace

QByteArray ExportManifest::toJson() const
{
    QJsonArray paths;
    QJsonObject identities;
    QJsonArray planned;
    for (const ManifestFile &f : files) {
        paths.append(f.path);
        if (f.written)
            identities.insert(f.path, identityText(f));
        if (f.planned && f.written)
            planned.append(f.path); // a file without identity is planned anyway
    }
    QJsonArray imageList;
    for (const ManifestImage &i : images) {
        QJsonObject o{{"image", i.image}, {"frame", i.frame}, {"split", i.split}};
        if (!i.augmentation.isEmpty())
            o.insert(QStringLiteral("augmentation"), i.augmentation);
        imageList.append(o);
    }
    const QJsonObject root{{"tool", "MarkerLabel"},
                           {"manifest_version", version},
                           {"complete", complete},
                           {"version", MARKERLABEL_VERSION},
                           {"started_ns", QString::number(startedNs)},
                           {"project", project},
                           {"format", format},
                           {"dictionary", dictionary},
                           {"files", paths},
                           {"file_identities", identities},
                           {"replanned", planned},
                           {"images", imageList}};
    return QJsonDocument(root).toJson();
}

std::optional<ExportManifest> ExportManifest::fromJson(const QByteArray &bytes, QString *error)
{
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(bytes, &parseError);
    const QJsonObject root = doc.object();
    if (parseError.error != QJsonParseError::NoError || !doc.isObject() ||
        root.value(QLatin1String("tool")).toString() != QLatin1String("MarkerLabel")) {
        if (error)
            *error = QStringLiteral("not a MarkerLabel export manifest");
        return std::nullopt;
    }
    ExportManifest m;
    m.version = root.value(QLatin1String("manifest_version")).toInt(1);
    m.complete = root.value(QLatin1String("complete")).toBool();
    m.startedNs = root.value(QLatin1String("started_ns")).toString().toLongLong();
    m.project = root.value(QLatin1String("project")).toString();
    m.format = root.value(QLatin1String("format")).toString();
    m.dictionary = root.value(QLatin1String("dictionary")).toString();
    const QJsonObject identities = root.value(QLatin1String("file_identities")).toObject();
    QSet<QString> replanned;
    for (const QJsonValue &v : root.value(QLatin1String("replanned")).toArray())
        replanned.insert(v.toString());
    for (const QJsonValue &v : root.value(QLatin1String("files")).toArray()) {
        ManifestFile f;
        f.path = v.toString();
        if (!OutputFolder::isCleanRelative(f.path))
            continue; // an entry that points outside the folder is nobody's to remove
        const QStringList id = identities.value(f.path).toString().split(u':');
        if (id.size() == 2) {
            bool ok[2] = {};
            f.size = id[0].toLongLong(&ok[0]);
            f.mtimeNs = id[1].toLongLong(&ok[1]);
            f.written = ok[0] && ok[1];
        }
        f.planned = !f.written || replanned.contains(f.path);
        m.files.append(f);
    }
    for (const QJsonValue &v : root.value(QLatin1String("images")).toArray()) {
        const QJsonObject o = v.toObject();
        m.images.append({o.value(QLatin1String("image")).toString(),
                         o.value(QLatin1String("frame")).toString(),
                         o.value(QLatin1String("split")).toString(),
                         o.value(QLatin1String("augmentation")).toString()});
    }
    return m;
}

std::optional<ExportManifest> ExportManifest::read(const QString &folder, QString *error)
{
    const QString path = folder + u'/' + QLatin1String(kFileName);
    QFile file;
    const QFileInfo info(path);
    if (info.isSymLink() || (info.exists() && !info.isFile())) {
        if (error)
            *error = QStringLiteral("%1 is not a regular file").arg(path);
        return std::nullopt;
    }
    QString problem;
    if (!openRegularFile(path, file, &problem) || file.size() > kMaxBytes) {
        if (error)
            *error = QStringLiteral("%1 is not a MarkerLabel export (no readable %2)")
                         .arg(folder, QLatin1String(kFileName));
        return std::nullopt;
    }
    std::optional<ExportManifest> m = fromJson(file.readAll(), error);
    if (!m && error)
        *error = QStringLiteral("%1: %2").arg(path, *error);
    return m;
}

bool ExportManifest::stillOurs(const ManifestFile &file, const EntryStat &now) const
{
    if (!now.exists || now.directory || !(now.regular || now.symlink))
        return false;
    if (file.written && now.size == file.size && now.mtimeNs == file.mtimeNs)
        return true;
    if (version < 2)
        return true; // written before identities were recorded: the name is all there is
    return (file.planned || !file.written) && now.ctimeNs + kClockMarginNs >= startedNs;
}

QSet<QString> ExportManifest::framesIn(const QString &split) const
{
    QSet<QString> frames;
    for (const ManifestImage &image : images)
        if (image.split == split && image.augmentation.isEmpty())
            frames.insert(image.frame);
    return frames;
}

QMap<int, QString> ExportManifest::classNamesOf(const QString &folder)
{
    QFile yaml;
    QString problem;
    if (!openRegularFile(QDir(folder).filePath(QStringLiteral("data.yaml")), yaml, &problem))
        return {};
    const std::optional<YoloFormatIo::DataYaml> parsed =
        YoloFormatIo::readDataYaml(QString::fromUtf8(yaml.readAll()), nullptr);
    return parsed ? parsed->names : QMap<int, QString>();
}

} // namespace markerlabel
