#pragma once

#include "project/projectstore.h"

namespace markerlabel {

struct SuggestionSummary {
    int suggestions = 0;   // propagated labels written
    int flaggedFrames = 0; // frames newly flagged fewer_than_neighbours
};

// Suggests labels for the gaps in sequences: when a marker is labelled before and after a run
// of frames where it is missing, each gap frame gets a label with status `suggested`, source
// `propagated`, its corners interpolated between the two known ones. A frame with fewer labels
// than both its neighbours is flagged. Earlier propagated suggestions nobody acted on are
// replaced; people's decisions stay. Call on the store's thread after sequences are built.
class NeighbourSuggester
{
public:
    static constexpr int kMaxGap = 8; // frames; past that the interpolation is a guess

    static SuggestionSummary run(ProjectStore *store, QString *error = nullptr);
};

} // namespace markerlabel
