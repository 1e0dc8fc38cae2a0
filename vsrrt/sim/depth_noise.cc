#include "vsrrt/sim/depth_noise.h"

#include <cmath>
#include <limits>
#include <random>

#include "vsrrt/common/error.h"
#include "vsrrt/common/split_mix64.h"

namespace vsrrt {
namespace {

double Uniform01(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

void ApplyDepthNoise(const DepthNoise& noise, std::uint64_t frame, ImageF* depth_m) {
  if (!noise.enabled) return;
  if (!(noise.sigma_base >= 0) || !(noise.sigma_quadratic >= 0)) {
    Throw("depth noise sigma_base {} and sigma_quadratic {} must be >= 0", noise.sigma_base, noise.sigma_quadratic);
  }
  if (!(noise.dropout >= 0 && noise.dropout <= 1)) Throw("depth noise dropout {} must be in [0, 1]", noise.dropout);
  std::mt19937_64 rng(SplitMix64(noise.seed ^ (0xD1B54A32D192ED03ull * (frame + 1))).Next());  // seed mixed
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Gaussian samples by Box-Muller (portable: std::normal_distribution differs between libraries).
  bool have_spare = false;
  double spare = 0;
  for (float& z : depth_m->data) {
    const double drop = Uniform01(rng);
    double g;
    if (have_spare) {
      g = spare;
      have_spare = false;
    } else {
      const double u1 = 1.0 - Uniform01(rng), u2 = Uniform01(rng);
      const double r = std::sqrt(-2.0 * std::log(u1));
      g = r * std::cos(2 * M_PI * u2);
      spare = r * std::sin(2 * M_PI * u2);
      have_spare = true;
    }
    if (!std::isfinite(z)) continue;
    if (drop < noise.dropout) {
      z = nan;
      continue;
    }
    const double sigma = noise.sigma_base + noise.sigma_quadratic * double(z) * z;
    z = float(z + sigma * g);
  }
}

}  // namespace vsrrt
