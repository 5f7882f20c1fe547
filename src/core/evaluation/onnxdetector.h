#pragma once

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
    QRectF box; // image pixels
    double confidence = 0;
};

// An Ultralytics YOLOv8 / YOLO11 detect model exported to ONNX, run through OpenCV DNN:
// letterbox to the model's square input, RGB in [0, 1]; output [1, 4 + nc, N] (cx, cy, w, h in
// input pixels, then class scores) decoded with per-class NMS, or an end-to-end [1, N, 6]
// (x1, y1, x2, y2, score, class) used as it is. Class names and input size come from the ONNX
// metadata (`names`, `imgsz`). Not thread-safe: one instance per thread.
class OnnxDetector
{
public:
    static std::unique_ptr<OnnxDetector> load(const QString &path, QString *error);
    ~OnnxDetector();

    const QMap<int, QString> &names() const { return m_names; }
    QSize inputSize() const { return m_input; }
    QString path() const { return m_path; }

    // Detections at or above `minConfidence` after NMS at `nmsIou`; on error an empty list and
    // *error.
    QList<ModelDetection> detect(const QString &imagePath, double minConfidence, double nmsIou,
                                 QString *error);

    // Reads the metadata_props of an ONNX file (a protobuf) without a protobuf library.
    static QMap<QString, QString> readMetadata(const QByteArray &onnx);
    static QMap<int, QString> parseNames(const QString &pythonDict);

    // Where the letterboxed model input sits in the image: input = image * scale + (left, top).
    struct Letterbox {
        double scale = 1;
        int left = 0;
        int top = 0;
    };
    // Decodes one output tensor of `classCount` classes (0: unknown) into image detections; a
    // shape it does not know is nullopt with *error. Any tensor content is safe.
    static std::optional<QList<ModelDetection>> decodeOutput(const cv::Mat &output, int classCount,
                                                             const Letterbox &letterbox,
                                                             double minConfidence, double nmsIou,
                                                             QString *error);

private:
    OnnxDetector() = default;
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    QString m_path;
    QMap<int, QString> m_names;
    QSize m_input{640, 640};
};

} // namespace markerlabel
