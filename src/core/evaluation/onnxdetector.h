#pragma once

#include "domain/types.h"

#include <QMap>
#include <QRectF>
#include <QSize>
#include <QString>

#include <memory>
#include <optional>

namespace cv {
class Mat;
}

namespace markerlabel {

struct ModelDetection {
    int classIndex = 0;
    QRectF box; // image pixels; for pose and OBB models the box around the marker
    double confidence = 0;
    QList<QPointF> keypoints;       // pose models: image pixels, in the model's keypoint order
    std::optional<Corners> corners; // OBB models: the rotated box's corners, image pixels
};

// What an Ultralytics export predicts: its `task` and, for pose, `kpt_shape` ([K, 2 or 3]).
enum class ModelTask { Detect, Pose, Obb };
struct OutputLayout {
    ModelTask task = ModelTask::Detect;
    int keypoints = 0;    // K
    int keypointDims = 3; // x, y, and a visibility score when 3
    int extraRows() const // values per candidate after the class scores
    {
        return task == ModelTask::Obb ? 1 : task == ModelTask::Pose ? keypoints * keypointDims : 0;
    }
};

// An Ultralytics YOLOv8 / YOLO11 / YOLO26 model exported to ONNX, run through OpenCV DNN:
// letterbox to the model's input, RGB in [0, 1]. Outputs, by the metadata's `task`:
// detect [1, 4 + nc, N] (cx, cy, w, h in input pixels, then class scores), pose
// [1, 4 + nc + K·D, N] (then K keypoints of D values), OBB [1, 4 + nc + 1, N] (the angle in
// radians last), each decoded with per-class NMS; and the end-to-end exports used as they are:
// detect [1, N, 6] (x1, y1, x2, y2, score, class), pose [1, N, 6 + K·D], OBB [1, N, 7]
// (cx, cy, w, h, score, class, angle). Class names, input size, task and keypoint shape come
// from the ONNX metadata (`names`, `imgsz`, `task`, `kpt_shape`). Not thread-safe: one instance
// per thread.
class OnnxDetector
{
public:
    static std::unique_ptr<OnnxDetector> load(const QString &path, QString *error);
    ~OnnxDetector();

    const QMap<int, QString> &names() const { return m_names; }
    const OutputLayout &layout() const { return m_layout; }
    QSize inputSize() const { return m_input; }
    QString path() const { return m_path; }

    // What one frame's output may give, as Ultralytics' own NMS bounds it (max_nms, max_det):
    // a model emitting 100,000 boxes costs linear time, and the cut is named in `note`.
    static constexpr int kMaxCandidates = 30000; // the best boxes over the floor kept for NMS
    static constexpr int kMaxDetections = 300;   // detections a frame keeps after NMS

    // Detections at or above `minConfidence` after NMS at `nmsIou`; on error an empty list and
    // *error. `note` says where the limits above cut the model's output.
    QList<ModelDetection> detect(const QString &imagePath, double minConfidence, double nmsIou,
                                 QString *error, QString *note = nullptr);

    // Reads the metadata_props of an ONNX file (a protobuf) without a protobuf library.
    static QMap<QString, QString> readMetadata(const QByteArray &onnx);
    // `{0: 'C-CS1-O', 1: ...}` as a map; empty with *error for an index that is no class index
    // (negative, too large) or comes twice.
    static QMap<int, QString> parseNames(const QString &pythonDict, QString *error = nullptr);
    // The layout the metadata names (`task`, `kpt_shape`); detect when it names none. A task this
    // reader does not decode (segment, classify) is nullopt with *error.
    static std::optional<OutputLayout> layoutFrom(const QMap<QString, QString> &metadata,
                                                  QString *error);

    // Where the letterboxed model input sits in the image: input = image * scale + (left, top).
    struct Letterbox {
        double scale = 1;
        int left = 0;
        int top = 0;
    };
    // Decodes one output tensor of `classCount` classes (0: unknown) into image detections; a
    // shape it does not know is nullopt with *error. Any tensor content is safe.
    static std::optional<QList<ModelDetection>>
    decodeOutput(const cv::Mat &output, int classCount, const Letterbox &letterbox,
                 double minConfidence, double nmsIou, QString *error,
                 const OutputLayout &layout = {}, QString *note = nullptr);

private:
    OnnxDetector() = default;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    QString m_path;
    QMap<int, QString> m_names;
    OutputLayout m_layout;
    QSize m_input{640, 640};
};

} // namespace markerlabel
