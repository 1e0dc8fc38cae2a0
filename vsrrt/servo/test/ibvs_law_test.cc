#include "vsrrt/servo/ibvs_law.h"

#include <cmath>
#include <random>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// The interaction matrix of a point, written out (Chaumette and Hutchinson 2006, eq. 11).
Eigen::Matrix<double, 2, 6> PointInteraction(double x, double y, double Z) {
  Eigen::Matrix<double, 2, 6> L;
  L << -1 / Z, 0, x / Z, x * y, -(1 + x * x), y,  //
      0, -1 / Z, y / Z, 1 + y * y, -x * y, -x;
  return L;
}

std::vector<PointPair> RandomPairs(int n, std::uint64_t seed, double noise = 0.02) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), d(-noise, noise), z(0.25, 0.5);
  std::vector<PointPair> pairs(n);
  for (PointPair& p : pairs) {
    p.s_star = {xy(rng), xy(rng)};
    p.s = p.s_star + Eigen::Vector2d(d(rng), d(rng));
    p.Z_star = z(rng);
  }
  return pairs;
}

Vector6 HandWrittenLaw(const std::vector<PointPair>& pairs, double gain, InteractionMatrixType type) {
  Eigen::MatrixXd L(2 * pairs.size(), 6);
  Eigen::VectorXd e(2 * pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const auto Ld = PointInteraction(p.s_star.x(), p.s_star.y(), p.Z_star);
    const auto Lc = PointInteraction(p.s.x(), p.s.y(), p.Z_star);
    L.block<2, 6>(2 * i, 0) = type == InteractionMatrixType::kDesired ? Ld
                              : type == InteractionMatrixType::kCurrent ? Lc
                                                                        : Eigen::Matrix<double, 2, 6>(0.5 * (Ld + Lc));
    e.segment<2>(2 * i) = p.s - p.s_star;
  }
  const Eigen::MatrixXd L_pinv = L.completeOrthogonalDecomposition().pseudoInverse();
  return -gain * L_pinv * e;
}

TEST(IbvsLawTest, MatchesTheHandWrittenLawForEveryInteractionMatrix) {
  const auto pairs = RandomPairs(40, 3);
  for (InteractionMatrixType type :
       {InteractionMatrixType::kDesired, InteractionMatrixType::kCurrent, InteractionMatrixType::kMean}) {
    SCOPED_TRACE(to_string(type));
    ServoParams params;
    params.interaction = type;
    params.gain = 1.7;
    const IbvsLawResult r = ComputeIbvsLaw(pairs, params);
    const Vector6 expected = HandWrittenLaw(pairs, 1.7, type);
    EXPECT_LT((r.v_c - expected).norm(), 1e-9 * std::max(1.0, expected.norm())) << r.v_c.transpose() << "\n"
                                                                               << expected.transpose();
    EXPECT_EQ(r.rank, 6);
    EXPECT_DOUBLE_EQ(r.gain, 1.7);
  }
}

TEST(IbvsLawTest, InteractionMatrixIsViSPsPointMatrix) {
  const auto pairs = RandomPairs(5, 4);
  const Eigen::MatrixXd Ld = InteractionMatrix(pairs, true), Lc = InteractionMatrix(pairs, false);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_LT((Ld.block<2, 6>(2 * i, 0) - PointInteraction(pairs[i].s_star.x(), pairs[i].s_star.y(), pairs[i].Z_star)).norm(), 1e-12);
    EXPECT_LT((Lc.block<2, 6>(2 * i, 0) - PointInteraction(pairs[i].s.x(), pairs[i].s.y(), pairs[i].Z_star)).norm(), 1e-12);
  }
}

TEST(IbvsLawTest, ZeroErrorGivesZeroTwistAndTheTwistReducesTheError) {
  auto pairs = RandomPairs(20, 5, 0.0);
  const ServoParams params;
  EXPECT_LT(ComputeIbvsLaw(pairs, params).v_c.norm(), 1e-15);
  // First order: e_dot = L v = -lambda e when L is exact and of full rank (here the desired one, with the
  // features at the desired positions to first order).
  pairs = RandomPairs(20, 6, 1e-4);
  const IbvsLawResult r = ComputeIbvsLaw(pairs, params);
  const Eigen::MatrixXd L = InteractionMatrix(pairs, true);
  Eigen::VectorXd e(2 * pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) e.segment<2>(2 * i) = pairs[i].s - pairs[i].s_star;
  const Eigen::VectorXd e_dot = L * r.v_c;
  EXPECT_LT(e.dot(e_dot), 0);  // the error shrinks
}

TEST(IbvsLawTest, AdaptiveGainGrowsAsTheErrorShrinks) {
  ServoParams params;
  params.adaptive_gain = true;
  const double far = ComputeIbvsLaw(RandomPairs(20, 7, 0.1), params).gain;
  const double near = ComputeIbvsLaw(RandomPairs(20, 7, 0.001), params).gain;
  EXPECT_GT(near, far);
  EXPECT_LE(near, params.gain_at_zero + 1e-12);
  EXPECT_GE(far, params.gain_at_infinity - 1e-12);
}

TEST(IbvsLawTest, BadPairsAreNamed) {
  const ServoParams params;
  EXPECT_THROW(ComputeIbvsLaw(RandomPairs(2, 1), params), Error);
  auto pairs = RandomPairs(10, 1);
  pairs[4].Z_star = 0;
  try {
    ComputeIbvsLaw(pairs, params);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pair 4"), std::string::npos) << e.what();
  }
  pairs = RandomPairs(10, 1);
  pairs[2].s.x() = NAN;
  EXPECT_THROW(ComputeIbvsLaw(pairs, params), Error);
}

}  // namespace
}  // namespace vsrrt
