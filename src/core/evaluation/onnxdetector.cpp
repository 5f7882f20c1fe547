#include "evaluation/onnxdetector.h"

#include "files/regularfile.h"
#include "media/cvimage.h"

#include <QFile>
#include <QRegularExpression>

#include <algorithm>
#include <cmath>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace markerlabel {

namespace {
// Protobuf wire format, as far as ModelProto.metadata_props needs it.
bool readVarint(const QByteArray &b, qsizetype &at, quint64 *value)
{
    quint64 v = 0;
    for (int shift = 0; shift < 64 && at < b.size(); shift += 7) {
        const uchar c = uchar(b[at++]);
        v |= quint64(c & 0x7F) << shift;
        if (!(c & 0x80)) {
            *value = v;
            return true;
        }
    }
    return false;
}

bool skipField(const QByteArray &b, qsizetype &at, int wireType)
{
    quint64 v = 0;
    switch (wireType) {
    case 0:
        return readVarint(b, at, &v);
    case 1:
        at += 8;
        return at <= b.size();
    case 2:
        if (!readVarint(b, at, &v) || v > quint64(b.size() - at))
            return false;
        at += qsizetype(v);
        return true;
    case 5:
        at += 4;
        return at <= b.size();
    default:
        return false;
    }
}
} // namespace

QMap<QString, QString> OnnxDetector::readMetadata(const QByteArray &onnx)
{
    QMap<QString, QString> metadata;
    qsizetype at = 0;
    while (at < onnx.size()) {
        quint64 key = 0;
        if (!readVarint(onnx, at, &key))
            break;
        const int field = int(key >> 3), wireType = int(key & 7);
        if (field == 14 && wireType == 2) { // ModelProto.metadata_props
            quint64 length = 0;
            if (!readVarint(onnx, at, &length) || length > quint64(onnx.size() - at))
                break;
            const QByteArray entry = onnx.mid(at, qsizetype(length));
            at += qsizetype(length);
            QString k, v;
            qsizetype e = 0;
            while (e < entry.size()) {
                quint64 ek = 0, len = 0;
                if (!readVarint(entry, e, &ek))
                    break;
                if ((ek & 7) != 2) {
                    if (!skipField(entry, e, int(ek & 7)))
                        break;
                    continue;
                }
                if (!readVarint(entry, e, &len) || len > quint64(entry.size() - e))
                    break;
                const QString text = QString::fromUtf8(entry.mid(e, qsizetype(len)));
                e += qsizetype(len);
                ((ek >> 3) == 1 ? k : v) = text;
            }
            if (!k.isEmpty())
                metadata.insert(k, v);
        } else if (!skipField(onnx, at, wireType)) {
            break;
        }
    }
    return metadata;
}

QMap<int, QString> OnnxDetector::parseNames(const QString &pythonDict, QString *error)
{
    // A model has at most a few thousand classes; anything above is a damaged entry.
    constexpr qint64 kMaxClassIndex = 1 << 16;
    QMap<int, QString> names;
    static const QRegularExpression entry(
        QStringLiteral(R"re((-?\d+)\s*:\s*(?:'((?:[^'\\]|\\.)*)'|"((?:[^"\\]|\\.)*)"))re"));
    for (auto it = entry.globalMatch(pythonDict); it.hasNext();) {
        const QRegularExpressionMatch m = it.next();
        bool ok = false;
        const qint64 index = m.captured(1).toLongLong(&ok);
        const QString why = !ok || index < 0 || index > kMaxClassIndex
                                ? QStringLiteral("%1 is no class index (0 to %2)")
                                      .arg(m.captured(1))
                                      .arg(kMaxClassIndex)
                            : names.contains(int(index))
                                ? QStringLiteral("class %1 is named twice").arg(index)
                                : QString();
        if (!why.isEmpty()) {
            if (error)
                *error = QStringLiteral("its metadata 'names' is damaged: %1").arg(why);
            return {};
        }
        names.insert(int(index), m.captured(2).isNull() ? m.captured(3) : m.captured(2));
    }
    return names;
}

struct OnnxDetector::Impl {
    cv::dnn::Net net;
};

OnnxDetector::~OnnxDetector() = default;

std::unique_ptr<OnnxDetector> OnnxDetector::load(const QString &path, QString *error)
{
    auto fail = [&](const QString &message) -> std::unique_ptr<OnnxDetector> {
        if (error)
            *error = message;
        return nullptr;
    };
    // A model file is read whole (OpenCV parses it from memory); a FIFO or device is refused.
    constexpr qint64 kMaxModelBytes = 2LL << 30;
    QString problem;
    const std::optional<QByteArray> read = readRegularFile(path, kMaxModelBytes, &problem);
    if (!read)
        return fail(QStringLiteral("cannot read model %1: %2").arg(path, problem));
    const QByteArray &bytes = *read;
    std::unique_ptr<OnnxDetector> detector(new OnnxDetector);
    detector->m_impl = std::make_unique<Impl>();
    detector->m_path = path;
    try {
        detector->m_impl->net = cv::dnn::readNetFromONNX(
            reinterpret_cast<const char *>(bytes.constData()), size_t(bytes.size()));
    } catch (const cv::Exception &e) {
        return fail(QStringLiteral("%1 is not an ONNX model OpenCV %2 can load: %3")
                        .arg(path, QString::fromLatin1(CV_VERSION),
                             QString::fromStdString(e.msg).trimmed()));
    }
    if (detector->m_impl->net.empty())
        return fail(QStringLiteral("%1: OpenCV loaded an empty network").arg(path));
    const QMap<QString, QString> metadata = readMetadata(bytes);
    QString namesError;
    detector->m_names = parseNames(metadata.value(QStringLiteral("names")), &namesError);
    if (!namesError.isEmpty())
        return fail(QStringLiteral("%1: %2").arg(path, namesError));
    QString layoutError;
    const std::optional<OutputLayout> layout = layoutFrom(metadata, &layoutError);
    if (!layout)
        return fail(QStringLiteral("%1: %2").arg(path, layoutError));
    detector->m_layout = *layout;
    static const QRegularExpression digits(QStringLiteral("\\d+"));
    QList<int> size;
    for (auto it = digits.globalMatch(metadata.value(QStringLiteral("imgsz"))); it.hasNext();)
        size << it.next().captured().toInt();
    // What the metadata may ask for is capped: an input of [100000, 100000] would allocate 120 GB.
    constexpr int kLargestInput = 8192;
    for (int side : std::as_const(size))
        if (side > kLargestInput)
            return fail(QStringLiteral("%1: its metadata asks for an input of %2 pixels a side "
                                       "(imgsz); at most %3 is supported")
                            .arg(path)
                            .arg(side)
                            .arg(kLargestInput));
    if (size.size() == 2 && size[0] > 0 && size[1] > 0)
        detector->m_input = QSize(size[1], size[0]); // imgsz is [h, w]
    else if (size.size() == 1 && size[0] > 0)
        detector->m_input = QSize(size[0], size[0]);
    return detector;
}

QList<ModelDetection> OnnxDetector::detect(const QString &imagePath, double minConfidence,
                                           double nmsIou, QString *error, QString *note)
{
    auto fail = [&](const QString &message) {
        if (error)
            *error = message;
        return QList<ModelDetection>();
    };
    DecodedImage decoded = decodeImage(imagePath, false, kMaxImagePixels, &PixelBudget::shared());
    if (decoded.pixels.empty())
        return fail(QStringLiteral("%1: %2").arg(imagePath, decoded.error));
    const cv::Mat &image = decoded.pixels;
    // Letterbox as Ultralytics does: scale to fit, pad with grey 114, centred.
    const int S = m_input.width(), T = m_input.height();
    const double r = std::min(double(S) / image.cols, double(T) / image.rows);
    // A very thin image scales to less than a pixel on its short side: keep at least one.
    const int nw = std::clamp(int(std::round(image.cols * r)), 1, S),
              nh = std::clamp(int(std::round(image.rows * r)), 1, T);
    const int left = int(std::round((S - nw) / 2.0 - 0.1)),
              top = int(std::round((T - nh) / 2.0 - 0.1));
    cv::Mat resized, boxed(T, S, CV_8UC3, cv::Scalar(114, 114, 114));
    cv::resize(image, resized, cv::Size(nw, nh), 0, 0, cv::INTER_LINEAR);
    resized.copyTo(boxed(cv::Rect(left, top, nw, nh)));
    cv::Mat blob = cv::dnn::blobFromImage(boxed, 1.0 / 255.0, cv::Size(S, T), cv::Scalar(), true,
                                          false, CV_32F);
    cv::Mat out;
    try {
        m_impl->net.setInput(blob);
        out = m_impl->net.forward();
    } catch (
        const cv::Exception &e) { // this image; the next may work (the runner stops if none does)
        return fail(QStringLiteral("%1: inference failed with %2: %3")
                        .arg(imagePath, m_path, QString::fromStdString(e.msg).trimmed()));
    }
    QString decodeError;
    std::optional<QList<ModelDetection>> detections =
        decodeOutput(out, int(m_names.size()), Letterbox{r, left, top}, minConfidence, nmsIou,
                     &decodeError, m_layout, note);
    if (note && !note->isEmpty())
        *note = QStringLiteral("%1: %2").arg(imagePath, *note);
    if (!detections)
        return fail(QStringLiteral("%1: %2").arg(m_path, decodeError));
    return *detections;
}

namespace {
bool finite(const float *values, int count)
{
    return std::all_of(values, values + count, [](float v) { return std::isfinite(v); });
}

// Network input coordinates back to the image's, through the letterbox.
struct ToImage {
    double scale = 1;
    int left = 0, top = 0;
    QPointF point(double x, double y) const
    {
        return QPointF((x - left) / scale, (y - top) / scale);
    }
    QRectF operator()(double x1, double y1, double x2, double y2) const
    {
        return QRectF(point(x1, y1), point(x2, y2));
    }
};

// One candidate as the model gave it, in network input coordinates.
struct Candidate {
    int classIndex = 0;
    float score = 0;
    double cx = 0, cy = 0, w = 0, h = 0; // the box (for OBB the unrotated one)
    double angle = 0;                    // OBB, radians
    std::vector<float> keypoints;        // pose: K × D values
};

// Candidate → detection in image coordinates; nullopt for non-finite geometry (a broken model
// output is no detection).
std::optional<ModelDetection> toDetection(const Candidate &c, const OutputLayout &layout,
                                          const ToImage &toImage)
{
    if (!std::isfinite(c.cx) || !std::isfinite(c.cy) || !std::isfinite(c.w) ||
        !std::isfinite(c.h) || !std::isfinite(c.angle) ||
        !finite(c.keypoints.data(), int(c.keypoints.size())))
        return std::nullopt;
    ModelDetection d{c.classIndex,
                     toImage(c.cx - c.w / 2, c.cy - c.h / 2, c.cx + c.w / 2, c.cy + c.h / 2),
                     c.score,
                     {},
                     {}};
    if (layout.task == ModelTask::Obb) {
        const double ca = std::cos(c.angle) / 2, sa = std::sin(c.angle) / 2;
        const double dx[2] = {c.w * ca, -c.h * sa}, dy[2] = {c.w * sa, c.h * ca};
        Corners corners;
        const int signs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int k = 0; k < 4; ++k)
            corners[k] = toImage.point(c.cx + signs[k][0] * dx[0] + signs[k][1] * dx[1],
                                       c.cy + signs[k][0] * dy[0] + signs[k][1] * dy[1]);
        d.corners = corners;
        d.box = boundingBox(corners);
    }
    for (int k = 0; k + 1 < int(c.keypoints.size()); k += layout.keypointDims)
        d.keypoints << toImage.point(c.keypoints[size_t(k)], c.keypoints[size_t(k + 1)]);
    return d;
}

// End-to-end exports ([1, N, 6 + extra], NMS done by the model): detect and pose rows are
// x1 y1 x2 y2 score class [keypoints], OBB rows cx cy w h score class angle.
QList<ModelDetection> decodeEndToEnd(const float *data, int rows, int width,
                                     const OutputLayout &layout, const ToImage &toImage,
                                     double minConfidence, QString *note)
{
    QList<ModelDetection> result;
    for (int i = 0; i < rows; ++i) {
        if (result.size() >= OnnxDetector::kMaxDetections) {
            if (note)
                *note = QStringLiteral("the model gave more than %1 detections; the first %1 "
                                       "were kept")
                            .arg(OnnxDetector::kMaxDetections);
            break;
        }
        const float *row = data + qsizetype(i) * width;
        // NaN fails every comparison: written so that it is skipped, like scores below the floor.
        if (!(row[4] >= minConfidence) || !std::isfinite(row[4]) || !finite(row, 4) ||
            !(row[5] >= 0) || !(row[5] < 1e6f))
            continue;
        Candidate c;
        c.classIndex = int(std::lround(row[5]));
        c.score = row[4];
        if (layout.task == ModelTask::Obb) {
            c.cx = row[0], c.cy = row[1], c.w = row[2], c.h = row[3], c.angle = row[6];
        } else {
            c.cx = (row[0] + row[2]) / 2.0, c.cy = (row[1] + row[3]) / 2.0;
            c.w = row[2] - row[0], c.h = row[3] - row[1];
            c.keypoints.assign(row + 6, row + width);
        }
        if (const std::optional<ModelDetection> d = toDetection(c, layout, toImage))
            result.append(*d);
    }
    return result;
}

// Greedy NMS per class in falling score: each candidate is compared only with the boxes kept so
// far (at most kMaxDetections), so the work is linear in the candidates.
QList<ModelDetection> suppress(QList<ModelDetection> candidates, double nmsIou)
{
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const ModelDetection &x, const ModelDetection &y) {
                         return x.confidence > y.confidence;
                     });
    QList<ModelDetection> kept;
    for (const ModelDetection &c : candidates) {
        const bool overlaps = std::any_of(kept.cbegin(), kept.cend(), [&](const ModelDetection &k) {
            return k.classIndex == c.classIndex && iou(k.box, c.box) > nmsIou;
        });
        if (overlaps)
            continue;
        kept.append(c);
        if (kept.size() >= OnnxDetector::kMaxDetections)
            break;
    }
    return kept;
}

// Channel-first exports ([1, 4 + nc + extra, N]: per column cx cy w h, one score per class, then
// the angle or the keypoints): the best class per candidate at or above the floor, at most
// kMaxCandidates of them (the best), then per-class NMS on the boxes (for OBB the boxes around
// the rotated ones: markers do not overlap).
QList<ModelDetection> decodeChannels(const float *data, int rows, int columns, int nc,
                                     const OutputLayout &layout, const ToImage &toImage,
                                     double minConfidence, double nmsIou, QString *note)
{
    const int b = columns;
    auto at = [&](int row, int j) { return data[qsizetype(row) * b + j]; };
    struct Scored {
        int column;
        int classIndex;
        float score;
    };
    std::vector<Scored> scored;
    for (int j = 0; j < b; ++j) {
        Scored s{j, -1, 0};
        for (int k = 0; k < nc; ++k)
            if (const float score = at(4 + k, j); score > s.score) {
                s.score = score;
                s.classIndex = k;
            }
        if (s.classIndex >= 0 && s.score >= minConfidence && std::isfinite(s.score))
            scored.push_back(s);
    }
    const size_t over = scored.size();
    if (over > size_t(OnnxDetector::kMaxCandidates)) {
        std::nth_element(scored.begin(), scored.begin() + OnnxDetector::kMaxCandidates,
                         scored.end(),
                         [](const Scored &x, const Scored &y) { return x.score > y.score; });
        scored.resize(size_t(OnnxDetector::kMaxCandidates));
    }
    QList<ModelDetection> candidates;
    candidates.reserve(qsizetype(scored.size()));
    for (const Scored &s : scored) {
        Candidate c;
        c.classIndex = s.classIndex;
        c.score = s.score;
        const int j = s.column;
        c.cx = at(0, j), c.cy = at(1, j), c.w = at(2, j), c.h = at(3, j);
        if (layout.task == ModelTask::Obb)
            c.angle = at(4 + nc, j);
        for (int k = 4 + nc; layout.task == ModelTask::Pose && k < rows; ++k)
            c.keypoints.push_back(at(k, j));
        if (const std::optional<ModelDetection> d = toDetection(c, layout, toImage))
            candidates.append(*d);
    }
    QList<ModelDetection> kept = suppress(std::move(candidates), nmsIou);
    if (note && (over > size_t(OnnxDetector::kMaxCandidates) ||
                 kept.size() >= OnnxDetector::kMaxDetections))
        *note = QStringLiteral("the model gave %1 boxes over the confidence floor; the best %2 "
                               "were kept after NMS (at most %3 a frame, from at most %4 "
                               "candidates)")
                    .arg(over)
                    .arg(kept.size())
                    .arg(OnnxDetector::kMaxDetections)
                    .arg(OnnxDetector::kMaxCandidates);
    return kept;
}

QString shapeOf(const cv::Mat &out)
{
    QStringList dims;
    for (int i = 0; i < out.dims; ++i)
        dims << QString::number(out.size[i]);
    return u'[' + dims.join(QStringLiteral(", ")) + u']';
}

QString expectedShapes(const OutputLayout &layout)
{
    switch (layout.task) {
    case ModelTask::Obb:
        return QStringLiteral("[1, 4 + nc + 1, N] or [1, N, 7] for an OBB model");
    case ModelTask::Pose:
        return QStringLiteral("[1, 4 + nc + %1, N] or [1, N, 6 + %1] for a pose model with "
                              "kpt_shape [%2, %3]")
            .arg(layout.extraRows())
            .arg(layout.keypoints)
            .arg(layout.keypointDims);
    case ModelTask::Detect:
        break;
    }
    return QStringLiteral("[1, 4 + nc, N] or [1, N, 6]");
}
} // namespace

std::optional<OutputLayout> OnnxDetector::layoutFrom(const QMap<QString, QString> &metadata,
                                                     QString *error)
{
    OutputLayout layout;
    const QString task = metadata.value(QStringLiteral("task"), QStringLiteral("detect")).trimmed();
    if (task == QLatin1String("pose")) {
        layout.task = ModelTask::Pose;
        static const QRegularExpression shape(
            QStringLiteral("^\\[\\s*(\\d+)\\s*,\\s*([23])\\s*\\]$"));
        const QRegularExpressionMatch m =
            shape.match(metadata.value(QStringLiteral("kpt_shape")).trimmed());
        if (!m.hasMatch() || m.captured(1).toInt() < 1 || m.captured(1).toInt() > 64) {
            if (error)
                *error = QStringLiteral("a pose model needs kpt_shape [K, 2 or 3] in its metadata, "
                                        "not '%1'")
                             .arg(metadata.value(QStringLiteral("kpt_shape")));
            return std::nullopt;
        }
        layout.keypoints = m.captured(1).toInt();
        layout.keypointDims = m.captured(2).toInt();
    } else if (task == QLatin1String("obb")) {
        layout.task = ModelTask::Obb;
    } else if (task != QLatin1String("detect")) {
        if (error)
            *error = QStringLiteral("task '%1' is not one MarkerLabel reads (detect, pose, obb)")
                         .arg(task);
        return std::nullopt;
    }
    return layout;
}

std::optional<QList<ModelDetection>>
OnnxDetector::decodeOutput(const cv::Mat &out, int nc, const Letterbox &letterbox,
                           double minConfidence, double nmsIou, QString *error,
                           const OutputLayout &layout, QString *note)
{
    auto fail = [&](const QString &message) -> std::optional<QList<ModelDetection>> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    if (out.type() != CV_32F)
        return fail(QStringLiteral("output is not float32"));
    auto badShape = [&] {
        return fail(QStringLiteral("unexpected output shape %1; expected %2")
                        .arg(shapeOf(out), expectedShapes(layout)));
    };
    if (out.dims != 3 || out.size[0] != 1)
        return badShape();
    const int a = out.size[1], b = out.size[2];
    const ToImage toImage{letterbox.scale > 0 ? letterbox.scale : 1.0, letterbox.left,
                          letterbox.top};
    const float *data = out.ptr<float>();
    const int extra = layout.extraRows();
    const int endToEndWidth = layout.task == ModelTask::Obb ? 7 : 6 + extra;
    if (b == endToEndWidth && (nc == 0 || a != 4 + nc + extra))
        return decodeEndToEnd(data, a, b, layout, toImage, minConfidence, note);
    if (a <= 4 + extra)
        return badShape();
    if (nc > 0 && a - 4 - extra != nc)
        return fail(QStringLiteral("the output has %1 classes but the model's names list %2")
                        .arg(a - 4 - extra)
                        .arg(nc));
    return decodeChannels(data, a, b, a - 4 - extra, layout, toImage, minConfidence, nmsIou, note);
}

} // namespace markerlabel
