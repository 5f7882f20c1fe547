#include "domain/markerset.h"

#include <QJsonArray>
#include <QSet>

#include <algorithm>

namespace markerlabel {

namespace {
constexpr int maxListedIds = 1 << 20; // a typo like 0-99999999 must not allocate gigabytes

// RCLL machine markers (rulebook numbering since 2022): team digit, machine digit, side (1 =
// output).
QList<MarkerClass> rcllClasses()
{
    struct Machine {
        const char *name;
        int base;
    };
    constexpr Machine machines[] = {{"CS1", 1}, {"CS2", 3}, {"RS1", 11}, {"RS2", 13},
                                    {"BS", 21}, {"DS", 31}, {"SS", 41}};
    QList<MarkerClass> classes;
    for (int team = 1; team <= 2; ++team) {
        for (const Machine &m : machines) {
            for (int side = 0; side < 2; ++side) {
                const int id = team * 100 + m.base + side;
                const QString name = QStringLiteral("%1-%2-%3")
                                         .arg(QChar(team == 1 ? u'C' : u'M'))
                                         .arg(QLatin1String(m.name))
                                         .arg(QChar(side == 0 ? u'O' : u'I'));
                classes.append({id, 0, name});
            }
        }
    }
    return classes;
}
} // namespace

MarkerSet::MarkerSet(QString dictionary, QList<MarkerClass> classes)
    : m_dictionary(std::move(dictionary))
    , m_classes(std::move(classes))
{
    // Stable, so a set built from a list keeps its order among equal IDs (fromJson refuses those).
    std::stable_sort(
        m_classes.begin(), m_classes.end(),
        [](const MarkerClass &a, const MarkerClass &b) { return a.markerId < b.markerId; });
}

QStringList MarkerSet::presetNames()
{
    return {QStringLiteral("rcll")};
}

std::optional<MarkerSet> MarkerSet::preset(const QString &name)
{
    if (name.compare(QLatin1String("rcll"), Qt::CaseInsensitive) != 0)
        return std::nullopt;
    QList<MarkerClass> classes = rcllClasses();
    std::sort(classes.begin(), classes.end(),
              [](const MarkerClass &a, const MarkerClass &b) { return a.markerId < b.markerId; });
    for (int i = 0; i < classes.size(); ++i)
        classes[i].classIndex = i;
    return MarkerSet(QStringLiteral("DICT_ARUCO_ORIGINAL"), classes);
}

MarkerSet MarkerSet::fromIds(const QString &dictionary, QList<int> ids)
{
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    QList<MarkerClass> classes;
    classes.reserve(ids.size());
    for (int i = 0; i < ids.size(); ++i)
        classes.append({ids[i], i, QString::number(ids[i])});
    return MarkerSet(dictionary, classes);
}

std::optional<QList<int>> MarkerSet::parseIdList(const QString &text, QString *error)
{
    auto fail = [&](const QString &message) -> std::optional<QList<int>> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    QList<int> ids;
    const QStringList parts = text.split(u',', Qt::KeepEmptyParts);
    for (const QString &rawPart : parts) {
        const QString part = rawPart.trimmed();
        if (part.isEmpty())
            return fail(QStringLiteral("empty entry in ID list '%1'").arg(text));
        const qsizetype dash = part.indexOf(u'-', 1);
        bool okLow = false, okHigh = false;
        int low = 0, high = 0;
        if (dash < 0) {
            low = high = part.toInt(&okLow);
            okHigh = okLow;
        } else {
            low = part.left(dash).trimmed().toInt(&okLow);
            high = part.mid(dash + 1).trimmed().toInt(&okHigh);
        }
        if (!okLow || !okHigh || low < 0 || high < 0)
            return fail(QStringLiteral("'%1' is not an ID or a range like 0-249").arg(part));
        if (high < low)
            return fail(QStringLiteral("range '%1' runs backwards").arg(part));
        if (qint64(ids.size()) + high - low + 1 > maxListedIds)
            return fail(QStringLiteral("ID list '%1' is too long").arg(text));
        for (int id = low; id <= high; ++id)
            ids.append(id);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
}

QList<int> MarkerSet::whitelist() const
{
    QList<int> ids;
    ids.reserve(m_classes.size());
    for (const MarkerClass &c : m_classes)
        ids.append(c.markerId);
    return ids;
}

std::optional<MarkerClass> MarkerSet::classFor(int markerId) const
{
    auto it = std::lower_bound(m_classes.cbegin(), m_classes.cend(), markerId,
                               [](const MarkerClass &c, int id) { return c.markerId < id; });
    if (it != m_classes.cend() && it->markerId == markerId)
        return *it;
    return std::nullopt;
}

std::optional<MarkerClass> MarkerSet::classForDatasetName(const QString &name) const
{
    bool isNumber = false;
    const int id = name.toInt(&isNumber);
    return isNumber ? classFor(id) : classForName(name);
}

QHash<int, int> MarkerSet::markerIdsOfClassNames(const QMap<int, QString> &names,
                                                 QString *error) const
{
    QHash<int, int> ids;
    QStringList foreign;
    for (auto it = names.cbegin(); it != names.cend(); ++it) {
        if (const std::optional<MarkerClass> cls = classForDatasetName(it.value()))
            ids.insert(it.key(), cls->markerId);
        else
            foreign << QStringLiteral("%1 '%2'").arg(it.key()).arg(it.value());
    }
    if (foreign.isEmpty())
        return ids;
    const int shown = 8; // a COCO model has 80 names; the first few say enough
    QString listed = QStringList(foreign.mid(0, shown)).join(QStringLiteral(", "));
    if (foreign.size() > shown)
        listed += QStringLiteral(" and %1 more").arg(foreign.size() - shown);
    *error =
        QStringLiteral("%1 %2 no marker of this project: %3 (a class name must be a marker "
                       "ID or one of the project's class names, such as '%4')")
            .arg(foreign.size())
            .arg(foreign.size() == 1 ? QStringLiteral("class is") : QStringLiteral("classes are"),
                 listed, m_classes.isEmpty() ? QString() : m_classes.first().name);
    return {};
}

std::optional<MarkerClass> MarkerSet::classForName(const QString &name) const
{
    for (const MarkerClass &c : m_classes)
        if (c.name == name)
            return c;
    return std::nullopt;
}

QJsonObject MarkerSet::toJson() const
{
    QJsonArray classes;
    for (const MarkerClass &c : m_classes)
        classes.append(QJsonObject{{"id", c.markerId}, {"class", c.classIndex}, {"name", c.name}});
    return QJsonObject{{"dictionary", m_dictionary}, {"classes", classes}};
}

std::optional<MarkerSet> MarkerSet::fromJson(const QJsonObject &json, QString *error)
{
    const QString dictionary = json.value(QLatin1String("dictionary")).toString();
    if (dictionary.isEmpty()) {
        if (error)
            *error = QStringLiteral("marker set without a dictionary");
        return std::nullopt;
    }
    auto fail = [&](const QString &message) -> std::optional<MarkerSet> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    QList<MarkerClass> classes;
    QSet<int> markerIds, classIndices;
    for (const QJsonValue &v : json.value(QLatin1String("classes")).toArray()) {
        const QJsonObject o = v.toObject();
        const MarkerClass c{o.value(QLatin1String("id")).toInt(-1),
                            o.value(QLatin1String("class")).toInt(-1),
                            o.value(QLatin1String("name")).toString()};
        if (c.markerId < 0 || c.classIndex < 0)
            return fail(QStringLiteral("class map entry without id or class index"));
        // One class per ID and one ID per class: labels, exports and the sweep map both ways.
        if (markerIds.contains(c.markerId))
            return fail(QStringLiteral("class map lists marker ID %1 twice").arg(c.markerId));
        if (classIndices.contains(c.classIndex))
            return fail(
                QStringLiteral("class map gives class index %1 to two markers").arg(c.classIndex));
        markerIds.insert(c.markerId);
        classIndices.insert(c.classIndex);
        classes.append(c);
    }
    return MarkerSet(dictionary, classes);
}

} // namespace markerlabel
