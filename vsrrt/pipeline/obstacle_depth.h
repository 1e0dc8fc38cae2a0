#pragma once
// A depth estimate for a camera view from what perception found: every pixel's ray is cast against the
// obstacle boxes (the table and the objects), so the servo's interaction matrix can use the depth of
// the reference view instead of one rough constant — with what a real robot knows (the goal pose of
// the camera and the pedestal camera's boxes), not the simulator's truth.

#include <vector>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/obstacle.h"

namespace vsrrt {

/// Depth along the optical axis [m] of the nearest box face each pixel's ray meets, for a camera with
/// intrinsics K (distortion included) at X_WC; NaN where the ray meets no box in front of the camera (a box holding the camera is not seen).
/// Boxes are `Obstacle`s: centre pose X_FB in the same frame as X_WC, full extents `size`.
/// @throws vsrrt::Error on a non-finite pose or a box with a non-positive or non-finite extent.
ImageF DepthFromBoxes(const CameraIntrinsics& K, const Pose& X_WC, const std::vector<Obstacle>& boxes);

}  // namespace vsrrt
