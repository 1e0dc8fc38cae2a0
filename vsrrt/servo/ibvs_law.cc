#include "vsrrt/servo/ibvs_law.h"

#include <cmath>

#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/core/vpException.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/vs/vpServo.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

void CheckPairs(const std::vector<PointPair>& pairs) {
  if (pairs.size() < 3) Throw("IBVS law: {} point pairs given, at least 3 are needed", pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const PointPair& p = pairs[i];
    if (!p.s.allFinite() || !p.s_star.allFinite() || !std::isfinite(p.Z_star) || p.Z_star <= 0)
      Throw("IBVS law: pair {} is invalid: s = ({}, {}), s* = ({}, {}), Z* = {} (values must be finite, Z* > 0 [m])",
            i, p.s.x(), p.s.y(), p.s_star.x(), p.s_star.y(), p.Z_star);
  }
}

vpServo::vpServoIteractionMatrixType ToVisp(InteractionMatrixType type) {
  switch (type) {
    case InteractionMatrixType::kCurrent: return vpServo::CURRENT;
    case InteractionMatrixType::kMean: return vpServo::MEAN;
    case InteractionMatrixType::kDesired: break;
  }
  return vpServo::DESIRED;
}

}  // namespace

IbvsLawResult ComputeIbvsLaw(const std::vector<PointPair>& pairs, const ServoParams& params) {
  CheckPairs(pairs);
  // vpServo keeps pointers to the features: size both vectors before adding them.
  std::vector<vpFeaturePoint> s(pairs.size()), s_star(pairs.size());
  IbvsLawResult result;
  try {
    vpServo task;
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(ToVisp(params.interaction), vpServo::PSEUDO_INVERSE);
    vpAdaptiveGain gain;
    if (params.adaptive_gain)
      gain.initStandard(params.gain_at_zero, params.gain_at_infinity, params.gain_slope_at_zero);
    else
      gain.initFromConstant(params.gain);
    task.setLambda(gain);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      // The current depth is unknown: the desired one stands in (only used by CURRENT and MEAN).
      s[i].buildFrom(pairs[i].s.x(), pairs[i].s.y(), pairs[i].Z_star);
      s_star[i].buildFrom(pairs[i].s_star.x(), pairs[i].s_star.y(), pairs[i].Z_star);
      task.addFeature(s[i], s_star[i]);
    }
    const vpColVector v = task.computeControlLaw();
    for (int k = 0; k < 6; ++k) result.v_c[k] = v[k];
    result.rank = int(task.getTaskRank());
    const vpColVector e = task.getError();
    result.error_norm = e.frobeniusNorm();
    // The gain the law used: vpServo evaluates the adaptive gain at |e|_inf.
    result.gain = params.adaptive_gain ? gain.value_const(e.infinityNorm()) : params.gain;
    task.kill();
  } catch (const vpException& e) {
    Throw("IBVS law: ViSP failed with {} point pairs: {}", pairs.size(), e.getStringMessage());
  }
  if (!result.v_c.allFinite()) Throw("IBVS law: the camera twist is not finite ({} point pairs)", pairs.size());
  return result;
}

Eigen::MatrixXd InteractionMatrix(const std::vector<PointPair>& pairs, bool at_desired) {
  CheckPairs(pairs);
  Eigen::MatrixXd L(2 * pairs.size(), 6);
  try {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      vpFeaturePoint p;
      const Eigen::Vector2d& xy = at_desired ? pairs[i].s_star : pairs[i].s;
      p.buildFrom(xy.x(), xy.y(), pairs[i].Z_star);
      const vpMatrix Li = p.interaction();
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 6; ++c) L(2 * i + r, c) = Li[r][c];
    }
  } catch (const vpException& e) {
    Throw("interaction matrix: ViSP failed: {}", e.getStringMessage());
  }
  return L;
}

}  // namespace vsrrt
