#include "canvas/labelstyle.h"

#include <QCoreApplication>

namespace markerlabel::LabelStyle {

Kind kindOf(const Label &label)
{
    if (label.status == LabelStatus::Rejected)
        return Kind::Rejected;
    if (label.source == LabelSource::Manual)
        return Kind::Manual;
    switch (label.status) {
    case LabelStatus::Auto:
        return Kind::Automatic;
    case LabelStatus::Suggested:
        return Kind::Suggested;
    case LabelStatus::Accepted:
    case LabelStatus::Rejected:
        break;
    }
    return Kind::Accepted;
}

Look look(Kind kind)
{
    auto tr = [](const char *text) { return QCoreApplication::translate("LabelStyle", text); };
    switch (kind) {
    case Kind::Automatic:
        return {tr("automatic"),
                tr("Read by the detector, not yet reviewed (Space accepts the frame)"),
                QColor(0x66, 0xcc, 0xee), Qt::DashLine};
    case Kind::Suggested:
        return {tr("suggested"),
                tr("Proposed from neighbouring frames or a weak read; A accepts, R rejects"),
                QColor(0xf0, 0xe4, 0x42), Qt::DotLine};
    case Kind::Accepted:
        return {tr("accepted"), tr("A detector read a person accepted"), QColor(0x00, 0x99, 0x88),
                Qt::SolidLine};
    case Kind::Manual:
        return {tr("manual"), tr("Drawn or corrected by a person"), QColor(0x00, 0x72, 0xb2),
                Qt::SolidLine};
    case Kind::Rejected:
        return {tr("rejected"), tr("Rejected by a person: never exported"),
                QColor(0xd5, 0x5e, 0x00), Qt::DashDotLine};
    case Kind::Ignored:
        return {tr("not in the marker set"),
                tr("A marker the detector read whose ID is outside the project's marker set: "
                   "ignored, not missed"),
                QColor(0xa0, 0xa0, 0xa0), Qt::DotLine};
    case Kind::Hint:
        return {tr("where to look"),
                tr("Why the frame is flagged, at its place: a marker cut by the border, an unread "
                   "marker-like square, a marker too small to label. No label: draw one if it is "
                   "a marker"),
                QColor(0xff, 0xff, 0xff), Qt::DashDotDotLine};
    }
    return {};
}

QList<Kind> legendKinds()
{
    return {Kind::Automatic, Kind::Suggested, Kind::Accepted, Kind::Manual,
            Kind::Rejected,  Kind::Ignored,   Kind::Hint};
}

QPen pen(Kind kind, double width)
{
    QPen p(look(kind).colour, width, look(kind).line);
    p.setCapStyle(Qt::FlatCap);
    return p;
}

QColor haloFor(const QColor &colour)
{
    return colour.lightness() > 110 ? QColor(0, 0, 0, 150) : QColor(255, 255, 255, 170);
}

} // namespace markerlabel::LabelStyle
