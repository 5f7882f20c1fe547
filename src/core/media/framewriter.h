#pragma once

#include <QByteArray>
#include <QFuture>
#include <QString>
#include <QThreadPool>

#include <deque>
#include <functional>

#include <opencv2/core.hpp>

namespace markerlabel {

// Encodes and writes a bag's frames on every core while the bag is read on one. Memory in flight
// is bounded by bytes (kBudgetBytes, whatever the number of cores; one frame is always let
// through). Each frame's result comes back on the submitting thread, in submission order.
//
// A frame's file may already exist: an earlier import of the same recording wrote it, and then
// its bytes are the same and nothing is written. If the bytes differ (a different image at the
// same record time and position), the frame is written beside it under a name that carries its
// content hash, so no frame ever takes another's place. An earlier recording under the same name
// (a bag that grew) may hold the very frame: found there with the same bytes, it is that frame.
// Internal to src/core/media.
//
// `writeOrFind` is the same for one frame on the calling thread (videos).
class FrameWriter
{
public:
    static constexpr qint64 kBudgetBytes = 96LL << 20;

    struct Frame {
        QString file;          // where it should go
        QStringList earlierAt; // where an earlier recording under the same name kept it, if so
        cv::Mat pixels;        // a raw image: written as PNG
        QByteArray bytes;      // else these bytes as they are
    };
    struct Written {
        QString file;  // where it is (its own name, or the content-named one beside it)
        QString error; // empty when written or already there
    };
    using Done = std::function<void(const Written &)>;

    FrameWriter();
    ~FrameWriter();
    void submit(Frame frame, Done done);
    void drain();
    static Written writeOrFind(const Frame &frame);

private:
    static qint64 sizeOf(const Frame &frame);
    void finishOldest();

    QThreadPool m_pool;
    struct Pending {
        QFuture<Written> future;
        Done done;
        qint64 bytes = 0;
    };
    std::deque<Pending> m_pending;
    qint64 m_inFlight = 0;
};

} // namespace markerlabel
