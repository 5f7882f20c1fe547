// The decoder of a YOLO ONNX output tensor: any shape and any values (NaN, infinities, huge
// scores), for every task, give detections with finite boxes, keypoints and corners at or above
// the threshold, or an error.
#include "evaluation/onnxdetector.h"
#include "fuzzcheck.h"

#include <opencv2/core.hpp>

#include <cstring>

using namespace markerlabel;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 4)
        return 0;
    // Header: dims (1..4), then the sizes (1..64 each), the class count the model names give.
    const int dims = 1 + data[0] % 4;
    int shape[4] = {1, 1, 1, 1};
    for (int i = 0; i < dims; ++i)
        shape[i] = 1 + data[1 + i % 3] % 64;
    if (dims >= 1 && data[0] & 0x80)
        shape[0] = 1;
    const int classCount = data[3] % 40;
    size_t at = 4;
    cv::Mat out(dims, shape, CV_32F, cv::Scalar(0));
    float *values = out.ptr<float>();
    for (size_t i = 0; i < out.total() && at + 4 <= size; ++i, at += 4)
        std::memcpy(&values[i], data + at, 4);
    // The task from the header's high bits: detect, pose (1 to 8 keypoints of 2 or 3) or OBB.
    OutputLayout layout;
    layout.task = ModelTask((data[0] >> 4) % 3);
    if (layout.task == ModelTask::Pose) {
        layout.keypoints = 1 + data[2] % 8;
        layout.keypointDims = 2 + (data[2] >> 7);
    }
    QString error;
    const std::optional<QList<ModelDetection>> detections = OnnxDetector::decodeOutput(
        out, classCount, OnnxDetector::Letterbox{0.5, 0, 80}, 0.3, 0.45, &error, layout);
    if (!detections) {
        fuzz::require(!error.isEmpty(), "an error message for a refused tensor");
        return 0;
    }
    for (const ModelDetection &d : *detections) {
        fuzz::require(d.confidence >= 0.3, "at or above the threshold");
        fuzz::require(std::isfinite(d.confidence), "finite confidence");
        fuzz::require(fuzz::finite(d.box), "finite box");
        fuzz::require(d.classIndex >= 0, "non-negative class");
        for (const QPointF &p : d.keypoints)
            fuzz::require(std::isfinite(p.x()) && std::isfinite(p.y()), "finite keypoints");
        if (d.corners)
            for (const QPointF &p : *d.corners)
                fuzz::require(std::isfinite(p.x()) && std::isfinite(p.y()), "finite corners");
    }
    return 0;
}
