#pragma once

#include "detection/detectionstages.h"
#include "detection/stagetimes.h"

namespace markerlabel {

// One frame through the detector's stages (detectionstages.h), in their order: fills `result`,
// and `times` where given; may throw cv::Exception.
void runDetection(const DetectorConfig &config, const DetectorParts &parts, const cv::Mat &gray,
                  FrameDetection &result, StageTimes *times = nullptr);

} // namespace markerlabel
