#include "shortcuts.h"

#include <QCoreApplication>
#include <QSettings>

namespace markerlabel {

namespace {
QString tr(const char *text) { return QCoreApplication::translate("Shortcuts", text); }
QKeySequence key(const char *text) { return QKeySequence(QString::fromLatin1(text)); }
} // namespace

const QList<ShortcutSpec> &Shortcuts::specs()
{
    static const QList<ShortcutSpec> all{
        {"accept_next", tr("Accept frame and go to the next"), {key("Space"), key("Return"), key("Enter")}},
        {"next", tr("Next frame"), {key("D"), key("Right")}},
        {"previous", tr("Previous frame"), {key("A"), key("Left")}},
        {"next_flagged", tr("Next frame that needs review"), {key("J")}},
        {"next_label", tr("Select next label"), {key("Tab")}},
        {"previous_label", tr("Select previous label"), {key("Shift+Tab")}},
        {"pick_id", tr("Choose the selected label's ID from the list"), {key("I")}},
        {"delete_label", tr("Delete the selected label"), {key("Delete")}},
        {"reject_label", tr("Reject the selected label"), {key("R")}},
        {"draw_box", tr("Draw a new box, then pick its ID"), {key("W")}},
        {"accept_suggestions", tr("Accept all suggestions in the frame"), {key("Y")}},
        {"mark_negative", tr("Mark the frame negative (no markers)"), {key("N")}},
        {"mark_excluded", tr("Exclude the frame"), {key("X")}},
        {"undo", tr("Undo"), {key("Ctrl+Z")}},
        {"redo", tr("Redo"), {key("Ctrl+Shift+Z"), key("Ctrl+Y")}},
        {"toggle_labels", tr("Hide or show labels"), {key("H")}},
        {"fit", tr("Fit the frame to the window"), {key("F")}},
        {"actual_size", tr("Zoom to 1:1"), {key("Ctrl+1")}},
        {"hard_examples", tr("Show hard examples (flagged, blurriest first)"), {key("E")}},
        {"help", tr("Show or hide this help"), {key("F1"), key("?")}},
    };
    return all;
}

QList<QKeySequence> Shortcuts::keys(const QString &name)
{
    QSettings settings;
    const QString stored = settings.value(QStringLiteral("shortcuts/") + name).toString();
    if (!stored.isEmpty())
        return QKeySequence::listFromString(stored, QKeySequence::PortableText);
    for (const ShortcutSpec &spec : specs())
        if (spec.name == name)
            return spec.defaults;
    return {};
}

void Shortcuts::setKeys(const QString &name, const QList<QKeySequence> &keys)
{
    QSettings settings;
    settings.setValue(QStringLiteral("shortcuts/") + name, QKeySequence::listToString(keys, QKeySequence::PortableText));
}

void Shortcuts::resetAll()
{
    QSettings settings;
    settings.remove(QStringLiteral("shortcuts"));
}

} // namespace markerlabel
