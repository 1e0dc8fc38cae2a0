#pragma once
// Textures this project generates for the simulated world: rich and non-repetitive, so that keypoint
// detectors (ORB, SIFT, ...) find many stable features, and deterministic per seed.

#include <cstdint>

#include "vsrrt/common/image.h"

namespace vsrrt {

/// What a generated texture should look like.
enum class TextureStyle {
  kObject,  ///< Saturated multi-scale coloured noise with shapes, lines and text-like marks.
  kWood,    ///< Warped wood grain with knots and scratches (the table top); muted colours.
  kFloor,   ///< Grey tiles with mottled noise (background).
};

/// Generates an RGB (3-channel) texture of `width` x `height` [texel]; the same seed and size give the
/// same image on every run. @throws vsrrt::Error when a size is not positive.
ImageU8 GenerateTexture(std::uint32_t seed, int width, int height, TextureStyle style = TextureStyle::kObject);

/// Generates the six faces of a cube texture in MuJoCo's order (+X, -X, +Y, -Y, +Z, -Z), each
/// `face_size` square, stacked vertically: an RGB image of face_size x (6 * face_size). Every face differs.
ImageU8 GenerateCubeTexture(std::uint32_t seed, int face_size, TextureStyle style = TextureStyle::kObject);

}  // namespace vsrrt
