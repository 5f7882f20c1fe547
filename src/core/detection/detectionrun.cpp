#include "detection/detectionrun.h"

#include <QElapsedTimer>

namespace markerlabel {

namespace {
// Adds the time since the last call to the stage given, where times are kept.
class StageClock
{
public:
    explicit StageClock(StageTimes *times)
        : m_times(times)
    {
        if (m_times)
            m_clock.start();
    }
    void done(StageTimes::Stage stage)
    {
        if (!m_times)
            return;
        m_times->nanoseconds[size_t(stage)] += m_clock.nsecsElapsed();
        m_clock.restart();
    }

private:
    StageTimes *m_times;
    QElapsedTimer m_clock;
};
} // namespace

void runDetection(const DetectorConfig &config, const DetectorParts &parts, const cv::Mat &gray,
                  FrameDetection &result, StageTimes *times)
{
    const DetectionParams &params = config.params;
    const bool constrained = config.markers.whitelist().size() * params.soft.whitelistShare <=
                             aruco::dictionarySize(parts.dictionaryId);
    const StageContext ctx{config, params, parts, gray, constrained};
    StageClock clock(times);
    if (times)
        ++times->frames;

    result.width = gray.cols;
    result.height = gray.rows;
    const FrameMeasures measures = measureFrame(gray);
    result.sharpness = measures.sharpness;
    result.signature = measures.signature;
    clock.done(StageTimes::Measure);
    // Extra passes only where they can help. (A frame too small to hold a marker at half size
    // has nothing to gain.)
    const bool robust = config.passes == QLatin1String("robust") &&
                        std::min(gray.cols, gray.rows) >= 4 * params.gate.smallestReadable;
    const PlainReads plain = readPlain(ctx, measures, robust);
    clock.done(StageTimes::PlainRead);
    const Restorations restorations =
        restore(ctx, measures, plain, robust && robustPassesWanted(ctx, measures, plain));
    clock.done(StageTimes::Restoration);
    LabelBook book(ctx, result, plain.frameBlurred);
    labelCandidates(ctx, plain, restorations, book);
    clock.done(StageTimes::Labelling);
    if (!robust) {
        book.addPendingSuggestions(); // (half-size reads the frame did not confirm)
    } else {
        const Outlines outlines = traceOutlines(measures, restorations);
        const UnreadSquares unread =
            collectUnread(ctx, measures, plain, restorations, outlines, book);
        clock.done(StageTimes::UnreadSquares);
        softDecode(ctx, restorations, unread, book);
        clock.done(StageTimes::SoftDecoding);
        findCutMarker(ctx, measures, restorations, outlines, book);
        findCoveredMarker(ctx, measures, restorations, outlines, unread, book);
        clock.done(StageTimes::HiddenMarkers);
    }
    setFlags(ctx, book);
    clock.done(StageTimes::Flags);
    result.ok = true;
}

} // namespace markerlabel
