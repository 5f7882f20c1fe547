#pragma once

#include <QString>
#include <QStringList>

#include <optional>
#include <utility>

namespace markerlabel {

// The words a user types for an enum's values (CLI options, report fields), defined once next
// to the enum as a `keywordTable(E{})` overload returning pairs of {value, word}. The CLI parses
// with fromKeyword, prints with keywordOf and lists the choices in its messages with keywordList.
template<typename Enum> QString keywordOf(Enum value)
{
    for (const auto &[v, word] : keywordTable(Enum{}))
        if (v == value)
            return QString::fromLatin1(word);
    return {};
}

template<typename Enum> std::optional<Enum> fromKeyword(const QString &text)
{
    for (const auto &[v, word] : keywordTable(Enum{}))
        if (text == QLatin1String(word))
            return v;
    return std::nullopt;
}

// "copy, hardlink or symlink"
template<typename Enum> QString keywordList()
{
    QStringList words;
    for (const auto &[v, word] : keywordTable(Enum{}))
        words << QString::fromLatin1(word);
    const QString last = words.takeLast();
    return words.isEmpty() ? last
                           : words.join(QStringLiteral(", ")) + QStringLiteral(" or ") + last;
}

} // namespace markerlabel
