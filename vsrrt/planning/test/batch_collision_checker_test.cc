// The SIMD batch checker against the scalar sphere checker (the same spheres, in double) and against FCL
// on the exact link geometry: never "free" where either says "colliding", states and motions; the same
// verdicts on every SIMD target this CPU has.
#include <cstdlib>
#include <random>
#include <set>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "vsrrt/planning/batch_collision_checker.h"
#include "vsrrt/planning/fcl_collision_checker.h"
#include "vsrrt/planning/internal/batch_kernel.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

// Boxes, cylinders and spheres scattered through a workspace around (0, 0, z0) (seeded).
std::vector<CollisionObject> Clutter(std::uint64_t seed, double z0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-0.8, 0.8), z(-0.4, 0.7), side(0.03, 0.25), angle(-M_PI, M_PI);
  std::vector<CollisionObject> out;
  for (int i = 0; i < 9; ++i) {
    const Pose X = MakePose(Vector3(xy(rng), xy(rng), z0 + z(rng)), Vector3(angle(rng), angle(rng), angle(rng)));
    if (i % 3 == 0) out.push_back(MakeBox(fmt::format("box_{}", i), Vector3(side(rng), side(rng), side(rng)), X));
    else if (i % 3 == 1) out.push_back(MakeCylinder(fmt::format("cylinder_{}", i), side(rng) / 2, side(rng), X));
    else out.push_back(MakeSphere(fmt::format("sphere_{}", i), side(rng) / 2, X.translation()));
  }
  return out;
}

// Spheres only (no confirmation, static links as spheres), no padding: the batch checker's own geometry.
CollisionModelParams SpheresOnly(double link_padding = 0) {
  CollisionModelParams p;
  p.link_padding = link_padding;
  p.self_padding = 0;
  p.exact_confirmation = ExactConfirmation::kNone;
  p.exact_static_links = false;
  return p;
}

std::vector<int> AllJoints(const RobotModel& m) {
  std::vector<int> all(m.num_movable());
  for (int k = 0; k < m.num_movable(); ++k) all[k] = k;
  return all;
}

// A scene of the Panda (meshes covered by spheres) or, without the shared data, Baxter's primitives.
struct Case {
  std::unique_ptr<PlanningScene> scene;
  std::string robot;
};

Case MakeCase(const CollisionModelParams& params) {
  Case c;
  if (const RobotDescription* panda = test::PandaDescription()) {
    c.scene = std::make_unique<PlanningScene>(*panda, params);
    c.scene->SetObstacles(Clutter(1, 0.4));
    c.robot = "panda";
  } else {
    c.scene = std::make_unique<PlanningScene>(test::BaxterDescription(), params);
    c.scene->SetObstacles(Clutter(1, 0.2));
    c.robot = "baxter";
  }
  return c;
}

TEST(BatchCollisionChecker, RunsInLanesOnlyWhereItsGeometryIsTheSpheres) {
  const Case spheres = MakeCase(SpheresOnly());
  EXPECT_EQ(BatchCollisionChecker::WhyNotVectorized(*spheres.scene), "");
  const RobotModel& m = spheres.scene->robot();
  BatchCollisionChecker batch(*spheres.scene, AllJoints(m), VectorX::Zero(m.num_movable()));
  EXPECT_TRUE(batch.vectorized());
  EXPECT_GE(batch.lanes(), 1);
  if (const RobotDescription* panda = test::PandaDescription()) {
    CollisionModelParams confirmed = SpheresOnly();
    confirmed.exact_confirmation = ExactConfirmation::kMeshes;
    EXPECT_NE(BatchCollisionChecker::WhyNotVectorized(PlanningScene(*panda, confirmed)).find("exact_confirmation"),
              std::string::npos);
    PlanningScene with_mesh(*panda, SpheresOnly());
    with_mesh.SetObstacles({MakeMesh("bowl", panda->model->links()[1].collision[0].mesh, Pose::Identity())});
    EXPECT_EQ(BatchCollisionChecker::WhyNotVectorized(with_mesh), "obstacle 'bowl' is a mesh");
    BatchCollisionChecker scalar(with_mesh, AllJoints(m), VectorX::Zero(m.num_movable()));
    EXPECT_FALSE(scalar.vectorized());
    EXPECT_EQ(scalar.target(), "scalar checker");
  }
}

TEST(BatchCollisionChecker, NeverFreeWhereTheScalarCheckerOrFclCollides) {
  const Case c = MakeCase(SpheresOnly());
  const RobotModel& m = c.scene->robot();
  const VectorX zero = VectorX::Zero(m.num_movable());
  BatchCollisionChecker batch(*c.scene, AllJoints(m), zero);
  GroupCollisionChecker scalar(*c.scene, AllJoints(m), zero);
  FclCollisionChecker fcl(*c.scene, FclGeometry::kLinkPrimitives);
  ASSERT_TRUE(batch.vectorized());
  std::mt19937_64 rng(3);
  int hits = 0, false_free = 0, fcl_false_free = 0, disagree = 0;
  const int kConfigurations = 100000;
  for (int i = 0; i < kConfigurations; ++i) {
    const VectorX q = test::RandomConfiguration(m, rng);
    const bool free = batch.IsFree(q.data());
    const bool scalar_free = scalar.IsFree(q);
    hits += !scalar_free;
    false_free += free && !scalar_free;
    disagree += free != scalar_free;
    if (free && i % 10 == 0) fcl_false_free += !fcl.IsFree(q);  // FCL is slow: every 10th free one
  }
  EXPECT_EQ(false_free, 0);
  EXPECT_EQ(fcl_false_free, 0);
  EXPECT_GT(hits, kConfigurations / 10);
  EXPECT_LT(hits, kConfigurations * 9 / 10);
  // The float margin (0.1 mm) refuses only configurations within it of a contact: about 1 in 1,000.
  EXPECT_LE(disagree, kConfigurations / 200) << disagree;
  std::printf("[ info ] %s, %d configurations on %s (%d lanes): %d colliding, %d verdicts differ from the scalar checker\n",
              c.robot.c_str(), kConfigurations, batch.target().c_str(), batch.lanes(), hits, disagree);
}

// With link_padding >= resolution / 2, no point of the unpadded robot reaches an obstacle between two
// free checked states (each point moves at most `resolution` between them, by the lever-arm bound): a
// motion called free is free on the exact geometry, checked by FCL at 10x the resolution.
TEST(BatchCollisionChecker, FreeMotionsAreFreeOnTheExactGeometry) {
  const double kResolution = 0.02;
  const Case c = MakeCase(SpheresOnly(kResolution / 2));
  const RobotModel& m = c.scene->robot();
  const VectorX zero = VectorX::Zero(m.num_movable());
  BatchCollisionChecker batch(*c.scene, AllJoints(m), zero);
  GroupCollisionChecker scalar(*c.scene, AllJoints(m), zero);
  CollisionModelParams unpadded = SpheresOnly();
  PlanningScene exact_scene(c.scene->collision_model_ptr()->description(), unpadded);
  exact_scene.SetObstacles(c.scene->obstacles());
  FclCollisionChecker fcl(exact_scene, FclGeometry::kLinkPrimitives);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> step(0, 0.15);
  int free_motions = 0, false_free = 0, fcl_checked = 0, fcl_false_free = 0;
  const int kMotions = 100000;
  // FCL on every 50th free motion (VSRRT_FCL_EVERY=1: on all of them, ~10 min).
  const char* every = std::getenv("VSRRT_FCL_EVERY");
  const int fcl_every = every ? std::max(1, std::atoi(every)) : 50;
  for (int i = 0; i < kMotions; ++i) {
    const VectorX a = test::RandomConfiguration(m, rng);
    if (!scalar.IsFree(a)) continue;
    VectorX b = a;
    for (int k = 0; k < m.num_movable(); ++k) b[k] += step(rng);
    const bool free = batch.IsMotionFree(a.data(), b.data(), kResolution);
    const bool scalar_free = scalar.IsMotionFree(a.data(), b.data(), kResolution);
    free_motions += free;
    false_free += free && !scalar_free;
    if (!free || i % fcl_every != 0) continue;  // FCL at 10x the resolution
    ++fcl_checked;
    const int n = scalar.MotionSteps(a.data(), b.data(), kResolution / 10);
    for (int k = 0; k <= n; ++k) {
      const VectorX q = a + (b - a) * (static_cast<double>(k) / n);
      if (!fcl.IsFree(q)) {
        ++fcl_false_free;
        break;
      }
    }
  }
  EXPECT_EQ(false_free, 0);
  EXPECT_EQ(fcl_false_free, 0);
  EXPECT_GT(free_motions, 1000);
  EXPECT_GT(fcl_checked, 20);
  std::printf("[ info ] %s, %d motions: %d free, %d of them checked by FCL at %.0f mm\n", c.robot.c_str(), kMotions,
              free_motions, fcl_checked, kResolution / 10 * 1000);
}

TEST(BatchCollisionChecker, SameVerdictsOnEverySimdTarget) {
  const Case c = MakeCase(SpheresOnly(0.01));
  const RobotModel& m = c.scene->robot();
  const VectorX zero = VectorX::Zero(m.num_movable());
  const std::vector<std::int64_t> targets = internal::BatchTargets();
  ASSERT_GE(targets.size(), 2u) << "expected a SIMD target and the scalar one";
  std::vector<std::vector<bool>> verdicts;
  std::vector<std::string> names;
  for (std::int64_t target : targets) {
    internal::UseBatchTargetForTest(target);
    BatchCollisionChecker batch(*c.scene, AllJoints(m), zero);
    names.push_back(fmt::format("{} ({} lanes)", batch.target(), batch.lanes()));
    std::mt19937_64 rng(5);
    std::vector<bool> v;
    for (int i = 0; i < 5000; ++i) {
      const VectorX a = test::RandomConfiguration(m, rng), b = test::RandomConfiguration(m, rng);
      v.push_back(batch.IsFree(a.data()));
      v.push_back(batch.IsMotionFree(a.data(), b.data(), 0.02));
    }
    verdicts.push_back(v);
  }
  internal::UseBatchTargetForTest(0);
  std::set<std::string> distinct(names.begin(), names.end());
  EXPECT_EQ(distinct.size(), names.size()) << "each target must really run";
  for (std::size_t t = 1; t < verdicts.size(); ++t) EXPECT_EQ(verdicts[t], verdicts[0]) << names[t] << " vs " << names[0];
  std::string list;
  for (const auto& n : names) list += n + "; ";
  std::printf("[ info ] targets: %s\n", list.c_str());
}

}  // namespace
}  // namespace vsrrt
