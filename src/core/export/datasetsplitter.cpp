#include "export/datasetsplitter.h"

#include <QMap>

#include <algorithm>
#include <functional>
#include <random>

namespace markerlabel {

QString keyword(Split split)
{
    return keywordOf(split);
}

std::optional<Split> splitFromString(const QString &text)
{
    return fromKeyword<Split>(text);
}

namespace {
// The split with the highest score; `score` returns nullopt for a split that must not be chosen.
// -1 when none may be chosen. Ties go to the earlier split (train, then val, then test).
int bestSplit(const std::array<double, kSplitCount> &share,
              const std::function<std::optional<double>(int)> &score)
{
    int best = -1;
    double bestScore = -1e18;
    for (int s = 0; s < kSplitCount; ++s) {
        if (share[s] <= 0)
            continue;
        const std::optional<double> value = score(s);
        if (value && *value > bestScore) {
            bestScore = *value;
            best = s;
        }
    }
    return best;
}

struct Group {
    QList<const SplitItem *> items;
    QMap<int, int> classes; // class -> labels in the group
    int labels = 0;
    std::optional<Split> fixed;
};
} // namespace

SplitResult DatasetSplitter::split(const QList<SplitItem> &items, const SplitOptions &options)
{
    // Group by sequence; a frame outside any sequence is its own group.
    QMap<QString, Group> byKey;
    for (const SplitItem &item : items) {
        const QString key = item.sequenceId > 0 ? QStringLiteral("s%1").arg(item.sequenceId)
                                                : QStringLiteral("f%1").arg(item.frameId);
        Group &g = byKey[key];
        g.items.append(&item);
        for (int c : item.classes)
            ++g.classes[c];
        g.labels += int(item.classes.size());
        if (item.fixed && !g.fixed)
            g.fixed = item.fixed;
    }
    QList<Group> groups = byKey.values();
    // Seeded Fisher-Yates with a fixed engine: the same seed gives the same split everywhere.
    std::mt19937_64 rng(options.seed);
    for (qsizetype i = groups.size() - 1; i > 0; --i)
        std::swap(groups[i], groups[qsizetype(rng() % quint64(i + 1))]);
    std::stable_sort(groups.begin(), groups.end(),
                     [](const Group &a, const Group &b) { return a.labels > b.labels; });

    QMap<int, int> totals;
    int backgroundTotal = 0;
    for (const Group &g : groups) {
        for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it)
            totals[it.key()] += it.value();
        if (g.labels == 0)
            backgroundTotal += int(g.items.size());
    }
    std::array<double, kSplitCount> share = options.ratios;
    if (options.perClass) {
        const double sum = (*options.perClass)[0] + (*options.perClass)[1] + (*options.perClass)[2];
        for (int s = 0; s < kSplitCount; ++s)
            share[s] = sum > 0 ? (*options.perClass)[s] / sum : 0;
    }
    auto target = [&](int s, int cls) {
        const int n = totals.value(cls);
        if (options.perClass) {
            const int wanted =
                (*options.perClass)[0] + (*options.perClass)[1] + (*options.perClass)[2];
            return n >= wanted ? double((*options.perClass)[s]) : share[s] * n;
        }
        return share[s] * n;
    };

    SplitResult result;
    std::array<QMap<int, int>, kSplitCount> have;
    auto assign = [&](const Group &g, Split s) {
        for (const SplitItem *item : g.items) {
            result.assignment.insert(item->frameId, s);
            ++result.images[int(s)];
            if (item->classes.isEmpty())
                ++result.backgrounds[int(s)];
        }
        for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it) {
            have[int(s)][it.key()] += it.value();
            result.labelsPerClass[int(s)][it.key()] += it.value();
        }
    };

    std::array<int, kSplitCount> backgroundHave{0, 0, 0};
    QList<const Group *> labelledIn[kSplitCount];
    for (const Group &g : groups) {
        if (g.fixed) {
            assign(g, *g.fixed);
            if (g.labels == 0)
                backgroundHave[int(*g.fixed)] += int(g.items.size());
            else
                labelledIn[int(*g.fixed)].append(&g);
            continue;
        }
        const int best =
            g.labels == 0
                ? bestSplit(share,
                            [&](int s) -> std::optional<double> {
                                return share[s] * backgroundTotal - backgroundHave[s];
                            })
                : bestSplit(share, [&](int s) -> std::optional<double> {
                      // Relative deficit: the split furthest from its share of these classes wins.
                      double score = 0;
                      bool wanted = false;
                      for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it) {
                          const double want = target(s, it.key());
                          const double deficit = want - have[s].value(it.key());
                          wanted |= deficit > 0;
                          score += want > 0 ? deficit / want : -1.0;
                      }
                      if (options.perClass && !wanted)
                          return std::nullopt; // this split already has its count of these classes
                      return score;
                  });
        if (best < 0) {
            for (const SplitItem *item : g.items)
                result.leftOut.append(item->frameId);
            continue;
        }
        if (g.labels == 0) {
            assign(g, Split(best));
            backgroundHave[best] += int(g.items.size());
            continue;
        }
        assign(g, Split(best));
        labelledIn[best].append(&g);
    }

    // Never an empty val split: training would stop at the first epoch's validation.
    const int val = int(Split::Val);
    if (labelledIn[val].isEmpty() && share[val] > 0) {
        for (int from : {int(Split::Train), int(Split::Test)}) {
            if (labelledIn[from].size() < 2)
                continue;
            auto smallest = std::min_element(
                labelledIn[from].begin(), labelledIn[from].end(),
                [](const Group *a, const Group *b) { return a->labels < b->labels; });
            const Group *g = *smallest;
            if (g->fixed)
                continue;
            labelledIn[from].erase(smallest);
            for (const SplitItem *item : g->items) {
                --result.images[from];
                if (item->classes.isEmpty())
                    --result.backgrounds[from];
            }
            for (auto it = g->classes.cbegin(); it != g->classes.cend(); ++it)
                result.labelsPerClass[from][it.key()] -= it.value();
            assign(*g, Split::Val);
            break;
        }
    }
    return result;
}

} // namespace markerlabel
