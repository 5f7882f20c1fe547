#include "export/augmenter.h"

#include "media/blur.h"
#include "media/cvimage.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace markerlabel {

namespace {
cv::Rect2d boxOf(const Corners &c)
{
    const QRectF r = boundingBox(c);
    return cv::Rect2d(r.x(), r.y(), r.width(), r.height());
}

void photometric(cv::Mat &bgr, const AugmentOptions &o, cv::RNG &rng)
{
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    std::vector<cv::Mat> ch;
    cv::split(hsv, ch);
    const double hueShift = rng.uniform(-o.hue, o.hue) * 180.0;
    ch[0].convertTo(ch[0], CV_32F);
    ch[0] += hueShift;
    cv::Mat wrapped = ch[0] + 180.0;
    for (int y = 0; y < wrapped.rows; ++y) {
        auto *row = wrapped.ptr<float>(y);
        for (int x = 0; x < wrapped.cols; ++x)
            row[x] = std::fmod(row[x], 180.0f);
    }
    wrapped.convertTo(ch[0], CV_8U);
    ch[1].convertTo(ch[1], CV_8U, 1.0 + rng.uniform(-o.saturation, o.saturation));
    const double contrast = 1.0 + rng.uniform(-o.contrast, o.contrast);
    const double brightness = std::max(0.15, 1.0 + rng.uniform(-o.brightness, o.brightness));
    const double mean = cv::mean(ch[2])[0];
    ch[2].convertTo(ch[2], CV_8U, contrast * brightness, (mean - contrast * mean) * brightness);
    cv::merge(ch, hsv);
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
}

std::optional<AugmentedImage> encode(const cv::Mat &bgr, QList<AugmentLabel> labels,
                                     QString description, QString *error)
{
    std::vector<uchar> buffer;
    if (!cv::imencode(".jpg", bgr, buffer, {cv::IMWRITE_JPEG_QUALITY, 95})) {
        if (error)
            *error = QStringLiteral("cannot encode the augmented image");
        return std::nullopt;
    }
    AugmentedImage out;
    out.jpeg = QByteArray(reinterpret_cast<const char *>(buffer.data()), qsizetype(buffer.size()));
    out.size = QSize(bgr.cols, bgr.rows);
    out.labels = std::move(labels);
    out.description = std::move(description);
    return out;
}

std::optional<cv::Mat> load(const QString &path, QString *error)
{
    DecodedImage decoded = decodeImage(path, false);
    if (decoded.pixels.empty()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(path, decoded.error);
        return std::nullopt;
    }
    return decoded.pixels;
}
} // namespace

Augmenter::Augmenter(AugmentOptions options)
    : m_options(options)
{}

namespace {
// Each marker (with some of its surroundings) pasted at a random free place on the other frame
// `image`; returns how many found a place.
int pasteMarkers(const cv::Mat &source, const QList<AugmentLabel> &labels, double scale,
                 cv::RNG &rng, cv::Mat &image, QList<AugmentLabel> &outLabels)
{
    std::vector<cv::Rect2d> taken;
    for (const AugmentLabel &l : outLabels) // the other frame's own markers
        taken.push_back(boxOf(l.corners));
    int pasted = 0;
    for (const AugmentLabel &l : labels) {
        const cv::Rect2d box = boxOf(l.corners);
        const double margin = 0.25 * std::max(box.width, box.height);
        const cv::Rect patchRect =
            cv::Rect(cv::Rect2d(box.x - margin, box.y - margin, box.width + 2 * margin,
                                box.height + 2 * margin)) &
            cv::Rect(0, 0, source.cols, source.rows);
        const double s = 1.0 + rng.uniform(0.0, scale);
        const cv::Size scaled(int(patchRect.width * s), int(patchRect.height * s));
        if (scaled.width >= image.cols || scaled.height >= image.rows)
            continue;
        for (int attempt = 0; attempt < 30; ++attempt) {
            const int y = rng.uniform(0, image.rows - scaled.height); // one draw per line: the same
            const int x =
                rng.uniform(0, image.cols - scaled.width); // seed, the same image with any compiler
            const cv::Point at(x, y);
            const cv::Rect2d place(at.x, at.y, scaled.width, scaled.height);
            if (std::any_of(taken.begin(), taken.end(),
                            [&](const cv::Rect2d &t) { return (t & place).area() > 0; }))
                continue;
            cv::Mat patch;
            cv::resize(source(patchRect), patch, scaled, 0, 0, cv::INTER_LINEAR);
            patch.copyTo(image(cv::Rect(at, scaled)));
            AugmentLabel moved = l;
            for (QPointF &p : moved.corners)
                p = QPointF(at.x + (p.x() - patchRect.x) * s, at.y + (p.y() - patchRect.y) * s);
            outLabels.append(moved);
            taken.push_back(place);
            ++pasted;
            break;
        }
    }
    return pasted;
}

// Scaled up and cropped back to the frame size, keeping every marker inside.
QString scaleAndCrop(cv::Mat &image, QList<AugmentLabel> &labels, double scale, cv::RNG &rng)
{
    // Scale up and crop back to the frame size, keeping every marker inside.
    double s = 1.0 + rng.uniform(0.0, scale);
    cv::Rect2d all;
    for (const AugmentLabel &l : labels)
        all = all.area() > 0 ? (all | boxOf(l.corners)) : boxOf(l.corners);
    for (; s > 1.0; s -= 0.05) {
        const double cw = image.cols / s, ch = image.rows / s; // crop size in source pixels
        if (labels.isEmpty() || (all.width < cw - 2 && all.height < ch - 2))
            break;
    }
    s = std::max(1.0, s);
    const double cw = image.cols / s, ch = image.rows / s;
    const double minX = labels.isEmpty() ? 0 : std::max(0.0, all.br().x + 1 - cw);
    const double maxX = labels.isEmpty() ? image.cols - cw : std::min(image.cols - cw, all.x - 1);
    const double minY = labels.isEmpty() ? 0 : std::max(0.0, all.br().y + 1 - ch);
    const double maxY = labels.isEmpty() ? image.rows - ch : std::min(image.rows - ch, all.y - 1);
    const double x0 =
        maxX > minX ? rng.uniform(minX, maxX) : std::clamp(minX, 0.0, image.cols - cw);
    const double y0 =
        maxY > minY ? rng.uniform(minY, maxY) : std::clamp(minY, 0.0, image.rows - ch);
    const cv::Mat affine = (cv::Mat_<double>(2, 3) << s, 0, -x0 * s, 0, s, -y0 * s);
    cv::Mat out;
    cv::warpAffine(image, out, affine, image.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
    image = out;
    for (AugmentLabel &l : labels)
        for (QPointF &p : l.corners)
            p = QPointF((p.x() - x0) * s, (p.y() - y0) * s);
    return QStringLiteral("scale x%1").arg(s, 0, 'f', 2);
}
} // namespace

std::optional<AugmentedImage>
Augmenter::augment(const QString &path, const QList<AugmentLabel> &labels, const QString &otherPath,
                   const QList<AugmentLabel> &otherLabels, quint64 key, QString *error) const
{
    cv::RNG rng(key * 0x9E3779B97F4A7C15ULL + 7);
    std::optional<cv::Mat> source = load(path, error);
    if (!source)
        return std::nullopt;
    cv::Mat image;
    QList<AugmentLabel> outLabels;
    QString description;
    const bool relocate = m_options.randomLocation && !otherPath.isEmpty() && !labels.isEmpty() &&
                          rng.uniform(0, 2) == 1;
    std::optional<cv::Mat> other = relocate ? load(otherPath, nullptr) : std::nullopt;
    if (other) {
        image = *other;
        outLabels = otherLabels;
        const int pasted = pasteMarkers(*source, labels, m_options.scale, rng, image, outLabels);
        description = QStringLiteral("random location (%1 markers)").arg(pasted);
        if (pasted == 0)
            other.reset(); // fall through to a scale-up of the source instead
    }
    if (!other) {
        image = *source;
        outLabels = labels;
        description = scaleAndCrop(image, outLabels, m_options.scale, rng);
    }
    photometric(image, m_options, rng);
    return encode(image, outLabels, description + QStringLiteral(", photometric"), error);
}

std::optional<AugmentedImage> Augmenter::blurSynthesis(const QString &path,
                                                       const QList<AugmentLabel> &labels,
                                                       quint64 key, QString *error) const
{
    cv::RNG rng(key * 0xD1B54A32D192ED03ULL + 11);
    std::optional<cv::Mat> image = load(path, error);
    if (!image)
        return std::nullopt;
    QString description;
    if (rng.uniform(0, 2) == 0) {
        const double length = rng.uniform(5.0, std::max(5.5, m_options.maxMotionBlur));
        const double angle = rng.uniform(0.0, 180.0);
        blur::motion(*image, length, angle);
        description = QStringLiteral("motion blur %1 px at %2 deg")
                          .arg(length, 0, 'f', 1)
                          .arg(angle, 0, 'f', 0);
    } else {
        const double radius = rng.uniform(2.0, std::max(2.5, m_options.maxDefocus));
        blur::defocus(*image, radius);
        description = QStringLiteral("defocus radius %1 px").arg(radius, 0, 'f', 1);
    }
    return encode(*image, labels, description, error);
}

} // namespace markerlabel
