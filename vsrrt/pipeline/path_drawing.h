#pragma once
// path.png: the planned end-effector path drawn over a camera's view of the scene.

#include <string>
#include <vector>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/planning/trajectory.h"
#include "vsrrt/robot/robot_model.h"

namespace vsrrt {

/// The positions p_W [m] of `tip_link` (nominal FK of `model`) along `trajectory` sampled at `rate_hz`
/// (empty for an empty trajectory). @throws vsrrt::Error as RobotModel::LinkPose.
std::vector<Vector3> PlannedTipPath(const RobotModel& model, const std::string& tip_link, const Trajectory& trajectory,
                                    double rate_hz);

/// `view` (RGB, taken by a camera with intrinsics K at X_WC) with the path of `tip_link` (nominal FK of
/// `model`) along `trajectory` sampled at `rate_hz` drawn as a yellow polyline, the start (green disc, at
/// `start`) and the goal position of `goal_X_WT` (red cross). An empty trajectory (planning failed)
/// draws the markers only; points behind the camera are skipped.
/// @throws vsrrt::Error when the view is not 3-channel K.width x K.height, or as RobotModel::LinkPose.
ImageU8 DrawPlannedPath(ImageU8 view, const CameraIntrinsics& K, const Pose& X_WC, const RobotModel& model,
                        const std::string& tip_link, const VectorX& start, const Pose& goal_X_WT,
                        const Trajectory& trajectory, double rate_hz);

}  // namespace vsrrt
