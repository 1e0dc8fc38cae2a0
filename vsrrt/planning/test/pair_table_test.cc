// The self pairs' tables (internal/pair_table.h): wherever a table clears a configuration, the pair's
// padded spheres are apart there (in double, from the body poses); a table for each checked pair of one
// chain with one or two revolute joints between its bodies, none across a slider.
#include "vsrrt/planning/internal/pair_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "vsrrt/planning/batch_collision_checker.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt::internal {
namespace {

constexpr double kMargin = BatchCollisionChecker::kFloatMargin;

// The smallest gap [m] between the padded spheres of bodies a and b at q (allowed link pairs left out).
double SmallestGap(const RobotCollisionModel& m, const VectorX& q, int a, int b) {
  std::vector<RigidTransform> X;
  m.BodyPoses(q.data(), &X);
  const double pad = m.params().self_padding + kMargin;
  double gap = std::numeric_limits<double>::infinity();
  for (int s = m.bodies()[a].sphere_begin; s < m.bodies()[a].sphere_end; ++s)
    for (int u = m.bodies()[b].sphere_begin; u < m.bodies()[b].sphere_end; ++u) {
      const CollisionSphere &cs = m.spheres()[s], &cu = m.spheres()[u];
      if (m.link_allowed(cs.link, cu.link)) continue;
      gap = std::min(gap, (X[a] * cs.p_BS - X[b] * cu.p_BS).norm() - (cs.radius + cu.radius + 2 * pad));
    }
  return gap;
}

// The table's verdict for q as the kernel reaches it (the cell index in float).
bool Cleared(const BatchPairTable& t, const VectorX& q) {
  float index = 0;
  for (int j = 0; j < t.num_joints; ++j) {
    const float cell = std::floor((static_cast<float>(q[t.q_row[j]]) - t.lo[j]) * t.inv_cell[j]);
    if (!(cell >= 0 && cell < static_cast<float>(t.cells[j]))) return false;
    index = index * static_cast<float>(t.cells[j]) + cell;
  }
  return t.may_collide[static_cast<std::size_t>(index)] == 0;
}

std::vector<int> AllJoints(const RobotCollisionModel& m) {
  std::vector<int> all(m.num_joints());
  for (int k = 0; k < m.num_joints(); ++k) all[k] = k;
  return all;
}

const RobotCollisionModel& Model() {
  static const RobotCollisionModel model = [] {
    CollisionModelParams p;
    p.exact_confirmation = ExactConfirmation::kNone;
    p.exact_static_links = false;
    const RobotDescription* panda = test::PandaDescription();
    return RobotCollisionModel(panda ? *panda : test::BaxterDescription(), p);
  }();
  return model;
}

TEST(PairTable, ClearedConfigurationsKeepThePairsSpheresApart) {
  const RobotCollisionModel& m = Model();
  const std::vector<int> all = AllJoints(m);
  const VectorX zero = VectorX::Zero(m.num_joints());
  std::mt19937_64 rng(11);
  int tables = 0, cleared = 0, samples = 0, too_near = 0;
  const int nb = static_cast<int>(m.bodies().size());
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      if (m.allowed(a, b) != AllowedReason::kChecked) continue;
      const auto table = BuildPairTable(m, all, zero, a, b, kMargin);
      if (!table) continue;
      ++tables;
      for (int i = 0; i < 20000; ++i) {
        const VectorX q = test::RandomConfiguration(m.robot(), rng);
        ++samples;
        if (!Cleared(*table, q)) continue;
        ++cleared;
        too_near += SmallestGap(m, q, a, b) <= 0;
      }
    }
  EXPECT_EQ(too_near, 0);
  EXPECT_GT(tables, 0);
  EXPECT_GT(cleared, samples / 4);  // not vacuous: the tables clear much of their pairs' joint space
  std::printf("[ info ] %s: %d pair tables, %d of %d random configurations cleared, all apart\n", m.robot().name().c_str(),
              tables, cleared, samples);
}

// Whether a table is built: one chain, one or two active revolute joints between the bodies.
TEST(PairTable, OnlyForPairsOneOrTwoRevoluteJointsApart) {
  const RobotCollisionModel& m = Model();
  const VectorX zero = VectorX::Zero(m.num_joints());
  const std::vector<int> all = AllJoints(m);
  const int nb = static_cast<int>(m.bodies().size());
  for (int a = 0; a < nb; ++a)
    for (int b = a + 1; b < nb; ++b) {
      if (m.bodies()[a].bound_radius < 0 || m.bodies()[b].bound_radius < 0) continue;
      int joints = 0;
      bool slider = false, chain = false;
      for (int x = b; x >= 0; x = m.bodies()[x].parent) {
        if (x == a) {
          chain = true;
          break;
        }
        ++joints;
        slider = slider || m.bodies()[x].prismatic;
      }
      const bool expected = chain && !slider && joints >= 1 && joints <= 2;
      EXPECT_EQ(BuildPairTable(m, all, zero, a, b, kMargin).has_value(), expected)
          << m.bodies()[a].name << " - " << m.bodies()[b].name;
      // With none of those joints active the pair's pose is fixed: no table.
      EXPECT_FALSE(BuildPairTable(m, {}, zero, a, b, kMargin).has_value());
    }
}

}  // namespace
}  // namespace vsrrt::internal
