#pragma once

#include <QStringList>

#include <array>

namespace markerlabel {

// Time spent in each stage of the detector, summed over the frames it was given (as apriltag's
// time profile does): what `detection_eval --verbose` prints.
struct StageTimes {
    enum Stage {
        Measure,
        PlainRead,
        Restoration,
        Labelling,
        UnreadSquares,
        SoftDecoding,
        HiddenMarkers,
        Flags,
        Count
    };
    static QStringList names()
    {
        return {QStringLiteral("measure"),        QStringLiteral("plain_read"),
                QStringLiteral("restoration"),    QStringLiteral("labelling"),
                QStringLiteral("unread_squares"), QStringLiteral("soft_decoding"),
                QStringLiteral("hidden_markers"), QStringLiteral("flags")};
    }
    std::array<qint64, Count> nanoseconds{};
    int frames = 0;
    void add(const StageTimes &other)
    {
        for (int i = 0; i < Count; ++i)
            nanoseconds[size_t(i)] += other.nanoseconds[size_t(i)];
        frames += other.frames;
    }
};

} // namespace markerlabel
