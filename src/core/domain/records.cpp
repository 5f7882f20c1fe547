#include "domain/records.h"

#include <iterator>

namespace markerlabel {

namespace {
const char *const filterKeywords[] = {
    "all",    "needs_review", "unreviewed", "has_suggestions", "accepted",
    "manual", "negatives",    "excluded",   "hard_examples",   "model_suggestions"};
static_assert(std::size(filterKeywords) == kFrameFilterCount);
} // namespace

QString keyword(FrameFilter filter)
{
    return QString::fromLatin1(filterKeywords[int(filter)]);
}

} // namespace markerlabel
