#pragma once
// How a camera with arbitrary intrinsics (principal point anywhere, fx != fy, radial/tangential
// distortion) is produced by a pinhole renderer with square pixels: either rendered directly with an
// off-centre frustum, or rendered as a larger undistorted pinhole image and remapped so that pixel
// (u, v) of the output shows the ray CameraIntrinsics::PixelToNormalized(u, v). Pure CPU, no GL.

#include <cstdint>
#include <vector>

#include "vsrrt/common/camera.h"
#include "vsrrt/common/image.h"

namespace vsrrt {

/// A pinhole with square pixels as the renderer draws it; pixel (u, v) shows the ray
/// ((u - cx) / f, (v - cy) / f, 1) of the optical frame (x right, y down, z forward).
struct PinholeRender {
  int width = 0, height = 0;  ///< [px]
  double f = 0;               ///< Focal length [px].
  double cx = 0, cy = 0;      ///< Principal point [px]; the centre of pixel (0, 0) is (0, 0).
};

/// Off-axis frustum of a PinholeRender at distance `near` [m] in the OpenGL camera frame
/// (x right, y up, looking along -z): the near-plane rectangle [left, right] x [bottom, top] [m].
struct Frustum {
  double left = 0, right = 0, bottom = 0, top = 0;
};

/// Plans the render of one camera and remaps rendered images to its intrinsics.
class VirtualCamera {
 public:
  /// @param max_width, max_height largest render the offscreen buffer allows [px].
  /// @throws vsrrt::Error when the intrinsics are invalid (non-positive size or focal length) or
  /// the distortion cannot be inverted over the image.
  VirtualCamera(const CameraIntrinsics& intrinsics, int max_width, int max_height);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  /// The image the renderer draws (equal in size to the output when no remap is needed).
  const PinholeRender& render() const { return render_; }
  /// True when the output is resampled from the render (distortion or fx != fy).
  bool needs_remap() const { return remap_; }

  /// Near-plane rectangle of the render for a near distance [m].
  Frustum FrustumAt(double near) const;

  /// RGB (or grey) output image from a render (rows top-down); bilinear sampling when remapping.
  /// @pre rendered has the size of render().
  ImageU8 RemapColor(const ImageU8& rendered) const;

  /// Depth output [m] from a rendered depth image [m] (NaN = nothing). Bilinear where the four
  /// neighbours agree (within 1% + 2 mm), else the nearest sample, so edges do not blend surfaces.
  ImageF RemapDepth(const ImageF& rendered) const;

 private:
  CameraIntrinsics intrinsics_;
  PinholeRender render_;
  bool remap_ = false;
  // Per output pixel: top-left sample index into the render and bilinear weights (x, y).
  std::vector<std::int32_t> index_;
  std::vector<float> wx_, wy_;
};

}  // namespace vsrrt
