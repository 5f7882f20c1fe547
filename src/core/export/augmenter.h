#pragma once

#include "domain/types.h"

#include <QByteArray>
#include <QSize>

#include <optional>

namespace markerlabel {

// Ranges of the paper's augmentation program (Table 1), each adjustable.
struct AugmentOptions {
    double brightness = 1.0;  // ±100 %
    double contrast = 0.5;    // ±50 %
    double hue = 0.028;       // ±2.8 % of the hue circle
    double saturation = 0.10; // ±10 %
    double scale = 0.5;       // up to +50 %
    bool randomLocation = true;
    double maxMotionBlur = 35; // px, blur synthesis
    double maxDefocus = 8;     // px radius, blur synthesis
};

struct AugmentLabel {
    int classIndex = 0;
    Corners corners{};
};

struct AugmentedImage {
    QByteArray jpeg;
    QSize size;
    QList<AugmentLabel> labels;
    QString description; // what was done, for the manifest
};

// Makes training variants of a labelled image with exactly transformed labels. No flips: a
// mirrored ArUco marker is another marker. Deterministic for a given seed and variant key.
class Augmenter
{
public:
    explicit Augmenter(AugmentOptions options = {});

    // Photometric changes plus either a scale-up or "random location" (the markers pasted at
    // random places onto `otherPath`'s image, whose own labels stay).
    std::optional<AugmentedImage> augment(const QString &path, const QList<AugmentLabel> &labels,
                                          const QString &otherPath,
                                          const QList<AugmentLabel> &otherLabels, quint64 key,
                                          QString *error) const;
    // Motion blur or defocus applied to a sharp frame: a hard example whose labels are exact.
    std::optional<AugmentedImage> blurSynthesis(const QString &path,
                                                const QList<AugmentLabel> &labels, quint64 key,
                                                QString *error) const;

private:
    AugmentOptions m_options;
};

} // namespace markerlabel
