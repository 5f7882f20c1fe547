#pragma once

#include "domain/types.h"

#include <QColor>
#include <QList>
#include <QPen>
#include <QString>

namespace markerlabel::LabelStyle {

// How a label is drawn. Colours are from the Okabe–Ito and Tol palettes and chosen to stay apart
// for protanopic and deuteranopic readers too (tst_labelstyle measures it); the line style says
// the same again without colour: solid for what a person confirmed or drew, dashed for an
// unreviewed automatic read, dotted for a proposal, dash-dot for a rejected label.
struct Look {
    QString name;    // as the legend says it
    QString meaning; // the legend's tooltip
    QColor colour;
    Qt::PenStyle line = Qt::SolidLine;
};

enum class Kind { Automatic, Suggested, Accepted, Manual, Rejected, Ignored, Hint };

Kind kindOf(const Label &label);
Look look(Kind kind);
inline Look lookFor(const Label &label)
{
    return look(kindOf(label));
}
QList<Kind> legendKinds();
QPen pen(Kind kind, double width);
QColor haloFor(const QColor &colour); // the outline under a line that keeps it visible on any image

} // namespace markerlabel::LabelStyle
