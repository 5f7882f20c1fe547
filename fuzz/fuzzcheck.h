#pragma once

// What every fuzz target checks besides "no crash, no sanitizer report": the invariants a parser
// promises its callers. A broken one aborts, which libFuzzer reports with the input.

#include <QRectF>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace markerlabel::fuzz {

inline void require(bool condition, const char *what)
{
    if (!condition) {
        std::fprintf(stderr, "invariant broken: %s\n", what);
        std::abort();
    }
}

inline bool finite(const QRectF &r)
{
    return std::isfinite(r.x()) && std::isfinite(r.y()) && std::isfinite(r.width()) &&
           std::isfinite(r.height());
}

} // namespace markerlabel::fuzz
