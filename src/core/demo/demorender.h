#pragma once

// The demo generator's drawing kit: marker and distractor textures pasted in perspective,
// backgrounds, lighting, sensor noise and JPEG, camera passes, and the ground-truth file. Used
// by the demo set (demogenerator.cpp) and the camera-like set (cameraset.cpp) only.

#include "demo/demogenerator.h"

#include <QDir>

#include <opencv2/core.hpp>

#include <array>
#include <functional>
#include <vector>

namespace markerlabel::demorender {

constexpr double kPi = 3.14159265358979323846;
using Quad = std::array<cv::Point2f, 4>;

// A square of side `side` around `centre`, turned by up to the given yaw and roll.
Quad makeQuad(cv::RNG &rng, cv::Point2f centre, double side, double maxYawDeg, double maxRollDeg);
cv::Rect2f quadBounds(const Quad &q, float pad);
void pasteTexture(cv::Mat &frame, const cv::Mat &texture, const Quad &quad);
cv::Mat markerTexture(int dictionaryId, int id, cv::RNG &rng);
cv::Mat distractorTexture(cv::RNG &rng);
cv::Mat background(cv::RNG &rng, cv::Size size);
void applyLighting(cv::Mat &frame, cv::RNG &rng);
bool writeJpeg(const cv::Mat &frameF, const QString &path, int quality, cv::RNG &rng,
               double noiseSigma, QString *error);
Corners toCorners(const Quad &q);

// A frame drawn and ready to be written: noise and JPEG quality are drawn with it, so the
// random sequence (and the set) stays what the seed says.
struct RenderedFrame {
    DemoFrame frame;
    cv::Mat image;
    int quality = 90;
    double noise = 0;
};

struct Placement {
    Quad quad;
    int id;
    bool whitelisted;
};
// Inside the frame (4 px in) and clear of everything placed before.
bool fits(const cv::Rect2f &r, const std::vector<cv::Rect2f> &taken, cv::Size size);

// How a camera pass is rendered; the defaults are the demo set's.
struct PassStyle {
    std::array<QString, 2> folders; // motion pass, focus pass
    double sideMin = 100, sideMax = 140, maxYaw = 30, maxRoll = 10;
    int qualityMin = 75;
    double noiseMin = 1, noiseMax = 4, maxTilt = 8, maxMotion = 1e9, defocusPeak = 8.5;
};
bool renderPass(const QDir &root, int s, int length, cv::Size size, const PassStyle &style,
                cv::RNG &rng, int dictionaryId, const QList<int> &ids,
                const std::function<cv::Mat(cv::Size)> &makeScene, QList<DemoFrame> &frames,
                QString *error, const std::function<void()> &onFrame);

bool writableDemoFolder(const QString &dir, QStringList ours, QString *error);
// The set's folders under `root`: after writableDemoFolder said it may be written.
bool makeFolders(const QDir &root, const QStringList &folders, QString *error);
bool writeGroundTruth(const QDir &root, quint64 seed, cv::Size size, const QString &style,
                      const QList<DemoFrame> &frames, QString *error);

} // namespace markerlabel::demorender
