#pragma once
// The depth camera's noise model: z' = z + N(0, sigma(z)), sigma(z) = sigma_base + sigma_quadratic * z^2,
// and a fraction of pixels dropped (NaN). Deterministic per (seed, frame).

#include <cstdint>

#include "vsrrt/common/image.h"
#include "vsrrt/sim/scene.h"

namespace vsrrt {

/// Adds noise to a metric depth image [m] in place (NaN pixels stay NaN). `frame` is mixed into the
/// seed so that successive frames differ while every run is reproducible. No-op when !noise.enabled.
/// @throws vsrrt::Error when a sigma is negative or the dropout fraction is outside [0, 1].
void ApplyDepthNoise(const DepthNoise& noise, std::uint64_t frame, ImageF* depth_m);

}  // namespace vsrrt
