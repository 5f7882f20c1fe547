#pragma once

#include "files/outputfolder.h"

#include <QByteArray>
#include <QList>
#include <QMap>
#include <QSet>
#include <QString>

#include <optional>

namespace markerlabel {

// One file an export lists as its own. A written file carries its size and modification time (to
// the nanosecond) as they were when the export wrote it, so it stays the export's only while it
// holds what the export wrote (a copy made with cp -a or rsync -a still does); a file only planned
// (listed before the export writes it, so a kill at any moment leaves a folder the next export can
// clean) carries none, and counts as the export's only if it changed status after the export
// started.
struct ManifestFile {
    QString path;         // relative to the dataset folder
    bool written = false; // size and mtimeNs are the file as the export wrote it
    bool planned = false; // the export may (re)create it after startedNs
    qint64 size = 0;
    qint64 mtimeNs = 0;
};

struct ManifestImage {
    QString image; // relative path of the image file
    QString frame; // the project frame's display name
    QString split;
    QString augmentation; // empty for an original image
};

// markerlabel-manifest.json: the one reader and writer of the file that says which files in a
// dataset folder an export wrote. Version 1 (before file identities) is read, never written.
struct ExportManifest {
    static constexpr auto kFileName = "markerlabel-manifest.json";
    static constexpr qint64 kMaxBytes = 256LL << 20;

    int version = 2;
    bool complete = false;
    qint64 startedNs = 0; // when the export that wrote it started (version 2)
    QString project;
    QString format;
    QString dictionary; // the marker set's OpenCV dictionary: what the classes' IDs are IDs of
    QList<ManifestFile> files;
    QList<ManifestImage> images;

    QByteArray toJson() const;
    // Empty when `bytes` is not a MarkerLabel manifest.
    static std::optional<ExportManifest> fromJson(const QByteArray &bytes, QString *error);
    // Reads the manifest of `folder` (a dataset folder path), following no link.
    static std::optional<ExportManifest> read(const QString &folder, QString *error);

    // The project frames whose original image (no augmented variant) went to `split`.
    QSet<QString> framesIn(const QString &split) const;
    // The class names in the data.yaml of the dataset `folder`; empty if it has none readable.
    static QMap<int, QString> classNamesOf(const QString &folder);

    // Whether the entry at `file.path` (as `now` says) is still the file the export wrote.
    bool stillOurs(const ManifestFile &file, const EntryStat &now) const;
};

} // namespace markerlabel
