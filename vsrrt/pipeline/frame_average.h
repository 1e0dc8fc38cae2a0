#pragma once
// Several views of a still scene from a still depth camera, averaged per pixel: a depth sensor's noise
// is independent from frame to frame, so the mean of n frames has 1/sqrt(n) of it. Perception takes the
// average (MissionParams::pedestal_frames_averaged) where one noisy frame would bias what is fitted to it
// (the pedestal camera's self-calibration).

#include <vector>

#include "vsrrt/pipeline/robot_interface.h"

namespace vsrrt {

/// One frame whose depth (or, for a sensor's cloud, organized cloud_C) is the per-pixel mean of the
/// frames' finite values, NaN where none has one; everything else (colour, pose, joints, truth) is the
/// first frame's. A single frame is returned as it is.
/// @throws vsrrt::Error when `frames` is empty or the frames differ in kind or size (naming which).
PedestalFrame AverageDepthFrames(std::vector<PedestalFrame> frames);

}  // namespace vsrrt
