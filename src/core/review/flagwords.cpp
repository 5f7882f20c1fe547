#include "review/flagwords.h"

#include "domain/types.h"

#include <QCoreApplication>

namespace markerlabel::FlagWords {

namespace {
struct Words {
    const char *flag;
    const char *name;
    const char *explanation;
};
const Words words[] = {
    {flag::NeedsReview, QT_TRANSLATE_NOOP("FlagWords", "needs review"),
     QT_TRANSLATE_NOOP("FlagWords", "A person should look: the reasons below")},
    {flag::NoMarkerFound, QT_TRANSLATE_NOOP("FlagWords", "no marker found"),
     QT_TRANSLATE_NOOP("FlagWords", "Nothing was read, though a marker-like square was seen")},
    {flag::RejectedCandidates, QT_TRANSLATE_NOOP("FlagWords", "unread marker-like squares"),
     QT_TRANSLATE_NOOP(
         "FlagWords",
         "Dark squares with a light margin that no pass could decode: perhaps a missed marker")},
    {flag::LowSharpness, QT_TRANSLATE_NOOP("FlagWords", "low sharpness"),
     QT_TRANSLATE_NOOP("FlagWords",
                       "Sharper frames are below the threshold (projects annotated before 0.6)")},
    {flag::MarkerAtBorder, QT_TRANSLATE_NOOP("FlagWords", "marker at the border"),
     QT_TRANSLATE_NOOP("FlagWords", "A label touches the image border: its corners may be cut")},
    {flag::IgnoredMarker, QT_TRANSLATE_NOOP("FlagWords", "marker outside the set"),
     QT_TRANSLATE_NOOP("FlagWords", "A marker was read whose ID is not in the project's marker "
                                    "set; drawn grey, never a label")},
    {flag::FewerThanNeighbours, QT_TRANSLATE_NOOP("FlagWords", "fewer than its neighbours"),
     QT_TRANSLATE_NOOP("FlagWords", "Neighbouring frames of the sequence hold more markers")},
    {flag::UncertainMarker, QT_TRANSLATE_NOOP("FlagWords", "uncertain marker"),
     QT_TRANSLATE_NOOP("FlagWords",
                       "A marker only one weak pass read: a suggestion to accept or reject")},
    {flag::SmallMarker, QT_TRANSLATE_NOOP("FlagWords", "small marker"),
     QT_TRANSLATE_NOOP("FlagWords", "A marker was read below the smallest side to label")},
    {flag::MarkerVanished, QT_TRANSLATE_NOOP("FlagWords", "marker vanished"),
     QT_TRANSLATE_NOOP("FlagWords",
                       "A marker labelled in the frames before and after is not labelled here")},
    {flag::UnreadableBlur, QT_TRANSLATE_NOOP("FlagWords", "too blurred to read"),
     QT_TRANSLATE_NOOP("FlagWords",
                       "Nothing was read and the frame is blurred past reading: label by hand")},
    {flag::MarkerCut, QT_TRANSLATE_NOOP("FlagWords", "marker cut by the border"),
     QT_TRANSLATE_NOOP("FlagWords", "A marker-like square runs off the image")},
    {flag::MarkerCovered, QT_TRANSLATE_NOOP("FlagWords", "marker partly covered"),
     QT_TRANSLATE_NOOP("FlagWords",
                       "A marker-like square has a corner covered by something in front")},
    {flag::ImageChanged, QT_TRANSLATE_NOOP("FlagWords", "image changed"),
     QT_TRANSLATE_NOOP("FlagWords", "The image file changed after it was reviewed: the labels "
                                    "kept are for the old image")},
    {flag::Blurred, QT_TRANSLATE_NOOP("FlagWords", "blurred"),
     QT_TRANSLATE_NOOP(
         "FlagWords",
         "Motion blur or defocus; read in full it is a hard example, the most valuable kind")},
};

const Words *find(const QString &flag)
{
    for (const Words &w : words)
        if (flag == QLatin1String(w.flag))
            return &w;
    return nullptr;
}
} // namespace

QString name(const QString &flag)
{
    const Words *w = find(flag);
    return w ? QCoreApplication::translate("FlagWords", w->name) : flag;
}

QString explanation(const QString &flag)
{
    const Words *w = find(flag);
    return w ? QCoreApplication::translate("FlagWords", w->explanation) : QString();
}

QStringList names(const QStringList &flags)
{
    QStringList out;
    for (const QString &f : flags)
        if (f != QLatin1String(flag::NeedsReview) || flags.size() == 1)
            out << name(f);
    return out;
}

QString explained(const Frame &frame, double lowSharpness)
{
    QStringList lines;
    for (const QString &f : frame.flags) {
        QString line = QStringLiteral("%1: %2").arg(name(f), explanation(f));
        if ((f == QLatin1String(flag::LowSharpness) || f == QLatin1String(flag::Blurred)) &&
            frame.sharpness >= 0)
            line += lowSharpness > 0
                        ? QCoreApplication::translate("FlagWords", " (sharpness %1, threshold %2)")
                              .arg(frame.sharpness, 0, 'f', 0)
                              .arg(lowSharpness, 0, 'f', 0)
                        : QCoreApplication::translate("FlagWords", " (sharpness %1)")
                              .arg(frame.sharpness, 0, 'f', 0);
        lines << line;
    }
    return lines.join(u'\n');
}

} // namespace markerlabel::FlagWords
