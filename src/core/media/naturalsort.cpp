#include "media/naturalsort.h"

#include <QFileInfo>

#include <algorithm>

namespace markerlabel {

namespace {
int compareNatural(const QString &a, const QString &b)
{
    qsizetype i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        if (a[i].isDigit() && b[j].isDigit()) {
            qsizetype ei = i, ej = j;
            while (ei < a.size() && a[ei].isDigit())
                ++ei;
            while (ej < b.size() && b[ej].isDigit())
                ++ej;
            // Compare by value without overflow: strip leading zeros, then length, then digits.
            qsizetype si = i, sj = j;
            while (si + 1 < ei && a[si] == u'0')
                ++si;
            while (sj + 1 < ej && b[sj] == u'0')
                ++sj;
            if (ei - si != ej - sj)
                return ei - si < ej - sj ? -1 : 1;
            for (qsizetype k = 0; k < ei - si; ++k)
                if (a[si + k] != b[sj + k])
                    return a[si + k] < b[sj + k] ? -1 : 1;
            i = ei;
            j = ej;
            continue;
        }
        const QChar ca = a[i].toCaseFolded(), cb = b[j].toCaseFolded();
        if (ca != cb)
            return ca < cb ? -1 : 1;
        ++i;
        ++j;
    }
    if (i < a.size() || j < b.size())
        return i < a.size() ? 1 : -1;
    return 0;
}
} // namespace

bool naturalLess(const QString &a, const QString &b)
{
    const int c = compareNatural(a, b);
    return c != 0 ? c < 0 : a < b; // total order: ties broken by exact text
}

void naturalSort(QStringList &paths)
{
    std::sort(paths.begin(), paths.end(), naturalLess);
}

NumberedName splitNumberedName(const QString &fileName)
{
    const QFileInfo info(fileName);
    const QString base = info.completeBaseName();
    qsizetype end = base.size();
    qsizetype start = end;
    while (start > 0 && base[start - 1].isDigit())
        --start;
    NumberedName name;
    name.suffix = info.suffix().isEmpty() ? QString() : u'.' + info.suffix();
    if (start == end || end - start > 15) {
        name.prefix = base;
        return name;
    }
    name.prefix = base.left(start);
    name.number = base.mid(start).toLongLong();
    return name;
}

} // namespace markerlabel
