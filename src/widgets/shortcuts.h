#pragma once

#include <QCoreApplication>
#include <QKeySequence>
#include <QList>
#include <QString>

namespace markerlabel {

// The review commands a key can trigger, with LabelImg/Yolo_Label-like defaults. The keys a
// person chose are kept in QSettings (group "shortcuts"); the help overlay and the settings
// dialog read the same list.
struct ShortcutSpec {
    QString name;           // stable settings key
    const char *sourceText; // what it does, untranslated
    QList<QKeySequence> defaults;
    QString text() const; // what it does, for menus and help, in the current language
};

class Shortcuts
{
    Q_DECLARE_TR_FUNCTIONS(Shortcuts)
public:
    static const QList<ShortcutSpec> &specs();
    static QList<QKeySequence> keys(const QString &name); // the user's choice, else the defaults
    static void setKeys(const QString &name, const QList<QKeySequence> &keys);
    static void resetAll();
};

} // namespace markerlabel
