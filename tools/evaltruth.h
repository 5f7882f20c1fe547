// The ground truth detection_eval scores against: the demo generator's sets, ../shared/realdata's
// photos, and blur ladders made of the photos.

#pragma once

#include "domain/types.h"

#include <QCommandLineParser>
#include <QList>
#include <QString>

#include <optional>

namespace markerlabel::eval {

struct TruthMarker {
    int id = 0;
    QRectF box;
    bool counted = true;    // false: outside the marker set, cut by the border or occluded: neither
                            // found nor missed
    bool hasBox = true;     // false: ground truth names the ID only
    bool wantsLook = false; // a whitelisted marker cut by the border or occluded: its frame should
                            // be flagged unless labelled
    QString kind;           // "cut" or "occluded" for those
};

struct TruthFrame {
    QString path;
    QString condition;
    QString dictionary;
    QList<TruthMarker> markers;
};

// The frames of every folder given (a real photo in two folders counts once), and the blur
// ladders when `--ladders DIR` asks for them; nullopt when a folder cannot be read (said on
// stderr).
std::optional<QList<TruthFrame>> readInputs(const QCommandLineParser &parser);

} // namespace markerlabel::eval
