#pragma once

#include <QString>
#include <QStringList>

namespace markerlabel {

struct Frame;

// A frame's flags in words for people: the list's tooltip, the frame header and the report's
// readers see "no marker found", not `no_marker_found`; each has a sentence saying why it is set.
namespace FlagWords {
QString name(const QString &flag);           // "no marker found"; an unknown flag as it is
QString explanation(const QString &flag);    // one sentence
QStringList names(const QStringList &flags); // needs_review left out: the others say why
// "flag: explanation" lines for a frame, with its measured sharpness where that is the reason.
QString explained(const Frame &frame, double lowSharpness = -1);
} // namespace FlagWords

} // namespace markerlabel
