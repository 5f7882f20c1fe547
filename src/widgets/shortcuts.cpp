#include "shortcuts.h"

#include <QCoreApplication>
#include <QSettings>

namespace markerlabel {

namespace {
QKeySequence key(const char *text)
{
    return QKeySequence(QString::fromLatin1(text));
}
} // namespace

QString ShortcutSpec::text() const
{
    return Shortcuts::tr(sourceText);
}

const QList<ShortcutSpec> &Shortcuts::specs()
{
    static const QList<ShortcutSpec> all{
        {"accept_next",
         QT_TRANSLATE_NOOP("Shortcuts", "Accept frame and go to the next"),
         {key("Space"), key("Return"), key("Enter")}},
        {"next", QT_TRANSLATE_NOOP("Shortcuts", "Next frame"), {key("D"), key("Right")}},
        {"previous", QT_TRANSLATE_NOOP("Shortcuts", "Previous frame"), {key("A"), key("Left")}},
        {"next_flagged",
         QT_TRANSLATE_NOOP("Shortcuts", "Next frame that needs review"),
         {key("J")}},
        {"next_label", QT_TRANSLATE_NOOP("Shortcuts", "Select next label"), {key("Tab")}},
        {"previous_label",
         QT_TRANSLATE_NOOP("Shortcuts", "Select previous label"),
         {key("Shift+Tab")}},
        {"pick_id",
         QT_TRANSLATE_NOOP("Shortcuts", "Choose the selected label's ID from the list"),
         {key("I")}},
        {"delete_label",
         QT_TRANSLATE_NOOP("Shortcuts", "Delete the selected label"),
         {key("Delete")}},
        {"reject_label", QT_TRANSLATE_NOOP("Shortcuts", "Reject the selected label"), {key("R")}},
        {"draw_box",
         QT_TRANSLATE_NOOP("Shortcuts", "Draw a new box, then pick its ID"),
         {key("W")}},
        {"draw_corners",
         QT_TRANSLATE_NOOP("Shortcuts", "Click a new marker's four corners, then pick its ID"),
         {key("Q")}},
        {"accept_suggestions",
         QT_TRANSLATE_NOOP("Shortcuts", "Accept all suggestions in the frame"),
         {key("Y")}},
        {"mark_negative",
         QT_TRANSLATE_NOOP("Shortcuts", "Mark the frame negative (no markers)"),
         {key("N")}},
        {"mark_excluded", QT_TRANSLATE_NOOP("Shortcuts", "Exclude the frame"), {key("X")}},
        {"undo", QT_TRANSLATE_NOOP("Shortcuts", "Undo"), {key("Ctrl+Z")}},
        {"redo", QT_TRANSLATE_NOOP("Shortcuts", "Redo"), {key("Ctrl+Shift+Z"), key("Ctrl+Y")}},
        {"toggle_labels", QT_TRANSLATE_NOOP("Shortcuts", "Hide or show labels"), {key("H")}},
        {"fit", QT_TRANSLATE_NOOP("Shortcuts", "Fit the frame to the window"), {key("F")}},
        {"actual_size", QT_TRANSLATE_NOOP("Shortcuts", "Zoom to 1:1"), {key("Ctrl+1")}},
        {"hard_examples",
         QT_TRANSLATE_NOOP("Shortcuts", "Show hard examples (flagged, blurriest first)"),
         {key("E")}},
        {"help", QT_TRANSLATE_NOOP("Shortcuts", "Show or hide this help"), {key("F1"), key("?")}},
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
    settings.setValue(QStringLiteral("shortcuts/") + name,
                      QKeySequence::listToString(keys, QKeySequence::PortableText));
}

void Shortcuts::resetAll()
{
    QSettings settings;
    settings.remove(QStringLiteral("shortcuts"));
}

} // namespace markerlabel
