#pragma once
// segmentation.png: the view with points coloured by what they became (table, robot, each cluster)
// and the obstacle boxes drawn, for a person to look at.

#include <optional>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/geometry.h"
#include "vsrrt/common/image.h"
#include "vsrrt/perception/point_cloud.h"
#include "vsrrt/perception/segmenter.h"

namespace vsrrt {

/// A camera to draw through: intrinsics and the camera's pose in the cloud's frame.
struct DrawingCamera {
  CameraIntrinsics intrinsics;
  Pose X_FC = Pose::Identity();
};

/// Pinhole intrinsics of an organized cloud given in its own camera's optical frame, fitted by least
/// squares to u = fx x/z + cx, v = fy y/z + cy over its finite points; nullopt when the cloud is not
/// organized, has fewer than 100 finite points, or the fit is off by more than 1 px (RMS) - i.e. the
/// cloud is not in a camera frame.
std::optional<CameraIntrinsics> EstimateIntrinsics(const PointCloud& cloud);

/// Draws a segmentation. Organized clouds are drawn in image space (one pixel per point; boxes
/// projected through `camera`, or through EstimateIntrinsics when the cloud is in its camera frame,
/// else not drawn). Unorganized clouds are drawn top-down onto the table plane (box footprints).
/// Colours: table green, robot blue, below-table / cropped / noise darkened, clusters a palette.
/// @pre result was computed from this cloud (labels.size() == cloud.size()).
ImageU8 DrawSegmentation(const PointCloud& cloud, const SegmentationResult& result,
                         const std::optional<DrawingCamera>& camera = std::nullopt);

/// Palette colour (R, G, B) of cluster k.
std::array<std::uint8_t, 3> ClusterColor(int k);

}  // namespace vsrrt
