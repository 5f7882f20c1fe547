#pragma once

#include "domain/keywords.h"

#include <QHash>
#include <QList>
#include <QString>

#include <array>
#include <optional>

namespace markerlabel {

enum class Split { Train = 0, Val = 1, Test = 2 };
inline constexpr int kSplitCount = 3;
constexpr std::array<std::pair<Split, const char *>, kSplitCount> keywordTable(Split)
{
    return {{{Split::Train, "train"}, {Split::Val, "val"}, {Split::Test, "test"}}};
}
QString keyword(Split split);
std::optional<Split> splitFromString(const QString &text);

struct SplitItem {
    qint64 frameId = 0;
    qint64 sequenceId = 0;      // frames of one sequence always land in the same split
    QList<int> classes;         // class index of each label; empty for a background image
    std::optional<Split> fixed; // a split the frame already has (kept unless re-splitting)
};

struct SplitOptions {
    std::array<double, kSplitCount> ratios{0.7, 0.15, 0.15};
    std::optional<std::array<int, kSplitCount>> perClass; // e.g. the paper's 130 / 25 / 200
    quint64 seed = 0;
    static std::array<int, kSplitCount> paperCounts() { return {130, 25, 200}; }
};

struct SplitResult {
    QHash<qint64, Split> assignment;
    QList<qint64> leftOut; // per-class counts already reached
    // labels per split and class, and images per split (background images included)
    std::array<QHash<int, int>, kSplitCount> labelsPerClass;
    std::array<int, kSplitCount> images{0, 0, 0};
    std::array<int, kSplitCount> backgrounds{0, 0, 0};
};

// Seeded, deterministic split: stratified by class (greedy, groups with the most labels first),
// sequence-aware (a sequence is one group), ratios or per-class counts, never an empty val split
// when there are at least two labelled groups.
class DatasetSplitter
{
public:
    static SplitResult split(const QList<SplitItem> &items, const SplitOptions &options);
};

} // namespace markerlabel
