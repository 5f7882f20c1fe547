#pragma once

#include <QHash>
#include <QJsonObject>
#include <QList>
#include <QMap>
#include <QString>

#include <optional>

namespace markerlabel {

struct MarkerClass {
    int markerId = 0;
    int classIndex = 0;
    QString name;
    friend bool operator==(const MarkerClass &, const MarkerClass &) = default;
};

// Which markers a project labels: the dictionary, the ID whitelist and the class map
// (marker ID -> dense class index and name). Plain value type, safe to copy across threads.
class MarkerSet
{
public:
    MarkerSet() = default;
    MarkerSet(QString dictionary, QList<MarkerClass> classes);

    // The built-in presets; currently "rcll" (DICT_ARUCO_ORIGINAL, the 28 machine markers).
    static std::optional<MarkerSet> preset(const QString &name);
    static QStringList presetNames();
    // A set labelling exactly `ids`, class indices in ascending ID order, names = the IDs.
    static MarkerSet fromIds(const QString &dictionary, QList<int> ids);

    // Parses "0-249,1000" style lists. On failure returns nullopt and sets *error.
    static std::optional<QList<int>> parseIdList(const QString &text, QString *error = nullptr);

    QString dictionary() const { return m_dictionary; }
    const QList<MarkerClass> &classes() const { return m_classes; }
    QList<int> whitelist() const;
    bool isEmpty() const { return m_classes.isEmpty(); }

    bool allows(int markerId) const { return classFor(markerId).has_value(); }
    std::optional<MarkerClass> classFor(int markerId) const;
    std::optional<MarkerClass> classForName(const QString &name) const;
    // A dataset's or a model's class name: an integer is the marker ID, anything else a class
    // name of this set.
    std::optional<MarkerClass> classForDatasetName(const QString &name) const;
    // A model's or dataset's class index -> marker ID, through classForDatasetName; empty with
    // *error naming every class that is no marker of this set.
    QHash<int, int> markerIdsOfClassNames(const QMap<int, QString> &names, QString *error) const;

    QJsonObject toJson() const;
    static std::optional<MarkerSet> fromJson(const QJsonObject &json, QString *error = nullptr);

    friend bool operator==(const MarkerSet &, const MarkerSet &) = default;

private:
    QString m_dictionary;
    QList<MarkerClass> m_classes; // sorted by marker ID
};

} // namespace markerlabel
