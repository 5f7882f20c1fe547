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

// Groups by sequence; a frame outside any sequence is its own group. Shuffled by the seed with a
// fixed engine (the same seed gives the same split everywhere), then the most labelled first.
QList<Group> groupsOf(const QList<SplitItem> &items, quint64 seed)
{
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
    std::mt19937_64 rng(seed);
    for (qsizetype i = groups.size() - 1; i > 0; --i)
        std::swap(groups[i], groups[qsizetype(rng() % quint64(i + 1))]);
    std::stable_sort(groups.begin(), groups.end(),
                     [](const Group &a, const Group &b) { return a.labels > b.labels; });
    return groups;
}

// One split of the groups: each goes where its classes (or, for backgrounds, the backgrounds)
// are furthest below their share.
class SplitRun
{
public:
    SplitRun(const QList<Group> &groups, const SplitOptions &options)
        : m_groups(groups)
        , m_options(options)
    {
        for (const Group &g : groups) {
            for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it)
                m_totals[it.key()] += it.value();
            if (g.labels == 0)
                m_backgroundTotal += int(g.items.size());
        }
        m_share = options.ratios;
        if (const auto &counts = options.perClass) {
            const double sum = (*counts)[0] + (*counts)[1] + (*counts)[2];
            for (int s = 0; s < kSplitCount; ++s)
                m_share[s] = sum > 0 ? (*counts)[s] / sum : 0;
        }
    }

    SplitResult run()
    {
        for (const Group &g : m_groups)
            place(g);
        ensureValidation();
        return m_result;
    }

private:
    // How many labels of `cls` split `s` should get.
    double target(int s, int cls) const
    {
        const int n = m_totals.value(cls);
        if (const auto &counts = m_options.perClass) {
            const int wanted = (*counts)[0] + (*counts)[1] + (*counts)[2];
            return n >= wanted ? double((*counts)[s]) : m_share[s] * n;
        }
        return m_share[s] * n;
    }

    // Relative deficit: the split furthest from its share of these classes wins.
    std::optional<double> labelledScore(const Group &g, int s) const
    {
        double score = 0;
        bool wanted = false;
        for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it) {
            const double want = target(s, it.key());
            const double deficit = want - m_have[s].value(it.key());
            wanted |= deficit > 0;
            score += want > 0 ? deficit / want : -1.0;
        }
        if (m_options.perClass && !wanted)
            return std::nullopt; // this split already has its count of these classes
        return score;
    }

    void assign(const Group &g, Split s)
    {
        for (const SplitItem *item : g.items) {
            m_result.assignment.insert(item->frameId, s);
            ++m_result.images[int(s)];
            if (item->classes.isEmpty())
                ++m_result.backgrounds[int(s)];
        }
        for (auto it = g.classes.cbegin(); it != g.classes.cend(); ++it) {
            m_have[int(s)][it.key()] += it.value();
            m_result.labelsPerClass[int(s)][it.key()] += it.value();
        }
        if (g.labels == 0)
            m_backgroundHave[int(s)] += int(g.items.size());
        else
            m_labelledIn[int(s)].append(&g);
    }

    void place(const Group &g)
    {
        if (g.fixed)
            return assign(g, *g.fixed);
        const int best =
            g.labels == 0
                ? bestSplit(m_share,
                            [&](int s) -> std::optional<double> {
                                return m_share[s] * m_backgroundTotal - m_backgroundHave[s];
                            })
                : bestSplit(m_share, [&](int s) { return labelledScore(g, s); });
        if (best < 0) {
            for (const SplitItem *item : g.items)
                m_result.leftOut.append(item->frameId);
            return;
        }
        assign(g, Split(best));
    }

    // Never an empty val split: training would stop at the first epoch's validation.
    void ensureValidation()
    {
        const int val = int(Split::Val);
        if (!m_labelledIn[val].isEmpty() || m_share[val] <= 0)
            return;
        for (int from : {int(Split::Train), int(Split::Test)}) {
            if (m_labelledIn[from].size() < 2)
                continue;
            auto smallest = std::min_element(
                m_labelledIn[from].begin(), m_labelledIn[from].end(),
                [](const Group *a, const Group *b) { return a->labels < b->labels; });
            const Group *g = *smallest;
            if (g->fixed)
                continue;
            m_labelledIn[from].erase(smallest);
            for (const SplitItem *item : g->items) {
                --m_result.images[from];
                if (item->classes.isEmpty())
                    --m_result.backgrounds[from];
            }
            for (auto it = g->classes.cbegin(); it != g->classes.cend(); ++it)
                m_result.labelsPerClass[from][it.key()] -= it.value();
            assign(*g, Split::Val);
            return;
        }
    }

    const QList<Group> &m_groups;
    const SplitOptions &m_options;
    QMap<int, int> m_totals;
    int m_backgroundTotal = 0;
    std::array<double, kSplitCount> m_share{};
    std::array<QMap<int, int>, kSplitCount> m_have;
    std::array<int, kSplitCount> m_backgroundHave{0, 0, 0};
    QList<const Group *> m_labelledIn[kSplitCount];
    SplitResult m_result;
};
} // namespace

SplitResult DatasetSplitter::split(const QList<SplitItem> &items, const SplitOptions &options)
{
    const QList<Group> groups = groupsOf(items, options.seed);
    return SplitRun(groups, options).run();
}

} // namespace markerlabel
