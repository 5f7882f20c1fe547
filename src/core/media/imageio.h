#pragma once

#include <QImage>
#include <QSize>
#include <QString>
#include <QStringList>

namespace markerlabel {

// Refuse images over this many pixels before decoding them (decompression bombs).
inline constexpr qint64 kMaxImagePixels = 100'000'000;
// Larger files are refused before they are read (a 100 MP PNG compresses to far less).
inline constexpr qint64 kMaxImageFileBytes = 512LL << 20;

QStringList imageSuffixes(); // lower case, without dot
QStringList videoSuffixes();
bool hasImageSuffix(const QString &path);
bool hasVideoSuffix(const QString &path);

struct ImageHeader {
    bool ok = false;
    QSize size; // as stored, before EXIF orientation; invalid when the header did not tell
    QString error;
};

// Cheap checks before decoding: readable, not empty, not truncated, within kMaxImagePixels.
ImageHeader checkImageFile(const QString &path, const QByteArray &bytes,
                           qint64 maxPixels = kMaxImagePixels);

// `stored` (the header's size) as the image is shown and detected: EXIF orientation applied, so
// a quarter turn swaps the sides.
QSize orientedSize(const QByteArray &bytes, QSize stored);

// The image as a person sees it: EXIF orientation applied, exactly as detection sees it.
QImage loadDisplayImage(const QString &path, QString *error = nullptr,
                        qint64 maxPixels = kMaxImagePixels);

} // namespace markerlabel
