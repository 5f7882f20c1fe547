#pragma once

#include "project/projectstore.h"

namespace markerlabel {

// Finds sequences: runs of frames that are neighbours in a video or a numbered series AND look
// continuous (their thumbnails match up to a small shift). Unrelated stills named IMG_0001,
// IMG_0002, ... share a series but not continuity, so they stay single frames.
class SequenceBuilder
{
public:
    static constexpr int kMinLength = 3;
    static constexpr double kMinSimilarity = 0.75;

    // Similarity of two signatures in [-1, 1]: the best normalised cross-correlation over
    // shifts of a few thumbnail pixels (a panning camera). -1 if they cannot be compared.
    static double similarity(const QByteArray &a, const QByteArray &b);

    // Sequence ids are 1-based and follow the frames' order; every frame gets an assignment.
    static QList<SequenceAssignment> build(const QList<FrameSignature> &frames);
};

} // namespace markerlabel
