#include "vsrrt/planning/trajectory.h"

#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/group_collision_checker.h"
#include "vsrrt/planning/motion_planner.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

// Limits hold at every sample, velocities match finite differences, and the ends are at rest.
void ExpectWithinLimits(const Trajectory& traj, const VectorX& vmax, const VectorX& amax) {
  const double dt = 1e-3;
  const auto samples = traj.Sample(1.0 / dt);
  ASSERT_GE(samples.size(), 2u);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    for (int j = 0; j < vmax.size(); ++j) {
      ASSERT_LE(std::abs(s.v[j]), vmax[j] * (1 + 1e-9)) << "t " << s.t << " joint " << j;
      ASSERT_LE(std::abs(s.a[j]), amax[j] * (1 + 1e-9)) << "t " << s.t << " joint " << j;
    }
    if (i > 0) {
      const double h = s.t - samples[i - 1].t;
      const VectorX fd = (s.q - samples[i - 1].q) / h;
      // The mean velocity over a step lies between the step's end velocities' extremes (bounded by vmax).
      for (int j = 0; j < vmax.size(); ++j) ASSERT_LE(std::abs(fd[j]), vmax[j] * (1 + 1e-9));
      ASSERT_LT((fd - 0.5 * (s.v + samples[i - 1].v)).cwiseAbs().maxCoeff(), 1e-6 + amax.maxCoeff() * h);
    }
  }
  EXPECT_LT(samples.front().v.norm(), 1e-12);
  EXPECT_LT(samples.back().v.norm(), 1e-12);
}

TEST(TimeParameterize, SingleSegmentIsATrapezoidOrATriangle) {
  const VectorX vmax = VectorX::Constant(2, 1.0), amax = VectorX::Constant(2, 2.0);
  // Long move: accelerate 0.5 s, cruise, decelerate 0.5 s: T = d / v + v / a = 2 + 0.5.
  Trajectory t = TimeParameterize({VectorX::Zero(2), (VectorX(2) << 2.0, 1.0).finished()}, vmax, amax);
  EXPECT_NEAR(t.duration(), 2.5, 1e-6);
  EXPECT_TRUE(t.Evaluate(t.duration()).q.isApprox((VectorX(2) << 2.0, 1.0).finished(), 1e-12));
  EXPECT_TRUE(t.Evaluate(0).q.isZero());
  ExpectWithinLimits(t, vmax, amax);
  // Short move: a triangle, T = 2 sqrt(d / a).
  t = TimeParameterize({VectorX::Zero(2), (VectorX(2) << 0.1, 0.0).finished()}, vmax, amax);
  EXPECT_NEAR(t.duration(), 2 * std::sqrt(0.1 / 2.0), 1e-4);
  ExpectWithinLimits(t, vmax, amax);
}

TEST(TimeParameterize, BlendsThroughWaypointsWithinLimits) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.5, 1.5), lim(0.5, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int d = 7;
    VectorX vmax(d), amax(d);
    for (int j = 0; j < d; ++j) vmax[j] = lim(rng), amax[j] = lim(rng);
    std::vector<VectorX> path;
    for (int i = 0; i < 2 + trial % 6; ++i) {
      VectorX q(d);
      for (int j = 0; j < d; ++j) q[j] = u(rng);
      path.push_back(q);
    }
    const Trajectory traj = TimeParameterize(path, vmax, amax);
    ExpectWithinLimits(traj, vmax, amax);
    for (std::size_t i = 0; i < path.size(); ++i)
      EXPECT_LE((traj.Evaluate(traj.waypoint_times()[i]).q - path[i]).cwiseAbs().maxCoeff(), 0.1 + 1e-9);
    EXPECT_TRUE(traj.Evaluate(0).q.isApprox(path.front(), 1e-12));
    EXPECT_TRUE(traj.Evaluate(traj.duration()).q.isApprox(path.back(), 1e-9));
    // Blending: faster than stopping at every waypoint, and never far from the polyline's corner.
    std::vector<bool> stop(path.size(), true);
    const Trajectory stopped = TimeParameterize(path, vmax, amax, stop);
    EXPECT_LE(traj.duration(), stopped.duration() + 1e-9);
    ExpectWithinLimits(stopped, vmax, amax);
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      EXPECT_TRUE(stopped.Evaluate(stopped.waypoint_times()[i]).q.isApprox(path[i], 1e-9));
  }
}

TEST(TimeParameterize, StopsOnRequestAndMergesDuplicates) {
  const VectorX vmax = VectorX::Constant(1, 1.0), amax = VectorX::Constant(1, 1.0);
  const std::vector<VectorX> path = {VectorX::Constant(1, 0.0), VectorX::Constant(1, 1.0), VectorX::Constant(1, 1.0),
                                     VectorX::Constant(1, 0.0)};
  // A reversal blends too, but turns within max_deviation of the waypoint.
  const Trajectory t = TimeParameterize(path, vmax, amax, {}, 0.05);
  const TrajectoryPoint turn = t.Evaluate(t.waypoint_times()[1]);
  EXPECT_NEAR(turn.q[0], 1.0, 0.05 + 1e-9);
  EXPECT_NEAR(turn.v[0], 0.0, 1e-9);
  EXPECT_LE(t.duration(), 4.0 + 1e-9);  // stopping exactly takes 2 x (1 / 1 + 1 / 1) = 4 s
  const Trajectory stopped = TimeParameterize(path, vmax, amax, {false, true, false, false});
  EXPECT_NEAR(stopped.duration(), 4.0, 1e-6);
  EXPECT_NEAR(stopped.Evaluate(2.0).q[0], 1.0, 1e-9);
  EXPECT_NEAR(stopped.Evaluate(2.0).v[0], 0.0, 1e-9);
  const Trajectory single = TimeParameterize({VectorX::Constant(1, 0.5)}, vmax, amax);
  EXPECT_EQ(single.duration(), 0.0);
  EXPECT_DOUBLE_EQ(single.Evaluate(1.0).q[0], 0.5);
}

TEST(TimeParameterize, BadInputThrows) {
  const VectorX v = VectorX::Constant(2, 1.0);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2)}, v, VectorX::Constant(3, 1.0)), Error);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2)}, v, VectorX::Zero(2)), Error);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2), VectorX::Zero(3)}, v, v), Error);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2), VectorX::Constant(2, NAN)}, v, v), Error);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2), VectorX::Ones(2)}, v, v, {true}), Error);
  EXPECT_THROW(TimeParameterize({VectorX::Zero(2), VectorX::Ones(2)}, v, v).Sample(0), Error);
  TimingParams p;
  p.velocity_scale = 1.5;
  VectorX a, b;
  EXPECT_THROW(JointLimitsFor(*test::Baxter(), p, &a, &b), Error);
  p = {};
  p.max_acceleration = {{"left_knee", 1.0}};
  EXPECT_THROW(JointLimitsFor(*test::Baxter(), p, &a, &b), Error);
}

TEST(TimeParameterize, ModelLimitsAndYaml) {
  const TimingParams p = ParseTimingParams(
      YAML::Load("{velocity_scale: 0.5, default_acceleration: 1.5, max_acceleration: {left_w2: 3.0}}"), "t.yaml");
  VectorX vmax, amax;
  JointLimitsFor(*test::Baxter(), p, &vmax, &amax);
  const RobotModel& robot = *test::Baxter();
  EXPECT_DOUBLE_EQ(vmax[test::Q(robot, "left_s0")], 0.75);  // URDF 1.5 rad/s
  EXPECT_DOUBLE_EQ(vmax[test::Q(robot, "left_w2")], 2.0);   // URDF 4.0 rad/s
  EXPECT_DOUBLE_EQ(amax[test::Q(robot, "left_w2")], 3.0);
  EXPECT_DOUBLE_EQ(amax[test::Q(robot, "left_s0")], 1.5);
  EXPECT_EQ(ToJson(p)["velocity_scale"], 0.5);
}

TEST(TimeParameterizeCollisionFree, PlannedPathSampledDenselyIsFree) {
  PlanningScene scene(test::BaxterCollision());
  scene.SetObstacles(test::Tabletop());
  // The unpadded scene: the robot itself (the padding is the margin the planner keeps).
  CollisionModelParams bare;
  bare.link_padding = 0;
  PlanningScene truth(test::BaxterDescription(), bare);
  truth.SetObstacles(test::Tabletop());
  GroupCollisionChecker truth_checker(truth, MakePlanningGroup(truth.robot(), test::BaxterSrdf(), "left_arm").joints, test::Neutral());

  TimingParams timing;
  VectorX vmax, amax;
  JointLimitsFor(scene.robot(), timing, &vmax, &amax);
  GroupCollisionChecker checker(scene, MakePlanningGroup(scene.robot(), test::BaxterSrdf(), "left_arm").joints, test::Neutral());
  const auto is_free = [&](const VectorX& q) { return scene.IsCollisionFree(q); };
  int stops_seen = 0;
  for (int seed = 0; seed < 4; ++seed) {
    PlanRequest r;
    r.group = "left_arm";
    r.start = test::Neutral();
    r.goal_pose = test::LookingDown(0.66 + 0.05 * seed, 0.2 - 0.1 * seed, 0.12);
    PlannerParams params;
    params.seed = seed;
    params.planner = "RRT";
    params.simplify = seed % 2 == 0;
    const PlanResult plan = Plan(scene, r, params);
    ASSERT_TRUE(plan.ok()) << plan.message;
    std::vector<int> stops;
    const Trajectory traj = TimeParameterizeCollisionFree(scene.collision_model(), plan.path, timing, is_free, &stops);
    stops_seen += static_cast<int>(stops.size());
    ExpectWithinLimits(traj, vmax, amax);
    EXPECT_TRUE(traj.Evaluate(traj.duration()).q.isApprox(plan.path.back(), 1e-9));
    for (const auto& s : traj.Sample(1000.0)) {
      VectorX a(7);
      const auto& joints = MakePlanningGroup(scene.robot(), test::BaxterSrdf(), "left_arm").joints;
      for (int i = 0; i < 7; ++i) a[i] = s.q[joints[i]];
      ASSERT_TRUE(truth_checker.IsFree(a)) << "seed " << seed << " t " << s.t << ": "
                                           << truth_checker.Check(a).Describe();
      ASSERT_NO_THROW(scene.CheckConfiguration(s.q, "sample", 1e-9));
    }
    const auto samples = traj.Sample(timing.control_rate_hz);
    EXPECT_NEAR(samples[1].t - samples[0].t, 0.01, 1e-12);
  }
  std::printf("[ timing ] waypoints made stops by blend collisions: %d\n", stops_seen);
}

TEST(TimeParameterizeCollisionFree, CollidingCornerBecomesAStop) {
  PlanningScene scene(test::BaxterCollision());
  const RobotModel& robot = scene.robot();
  const int s0 = test::Q(robot, "left_s0"), s1 = test::Q(robot, "left_s1");
  // An L-shaped path: s0 first, then s1; the blend cuts the corner through a ball placed there.
  VectorX a = test::Neutral(), b = a, c = a;
  b[s0] += 0.8;
  c[s0] += 0.8;
  c[s1] += 0.8;
  VectorX cut = a;
  cut[s0] += 0.55;
  cut[s1] += 0.25;
  const Vector3 p = scene.collision_model().LinkPose(cut, robot.LinkIndex("left_hand")).translation();
  scene.SetObstacles({MakeSphere("corner", 0.05, p)});
  ASSERT_TRUE(scene.IsMotionFree(a, b, 0.005));
  ASSERT_TRUE(scene.IsMotionFree(b, c, 0.005));
  const auto is_free = [&](const VectorX& q) { return scene.IsCollisionFree(q); };
  TimingParams timing;
  timing.default_acceleration = 0.5;  // wide blends
  VectorX vmax, amax;
  JointLimitsFor(robot, timing, &vmax, &amax);
  const Trajectory blended = TimeParameterize({a, b, c}, vmax, amax);
  bool blend_hits = false;
  for (const auto& s : blended.Sample(200)) blend_hits |= !scene.IsCollisionFree(s.q);
  ASSERT_TRUE(blend_hits) << "the test's ball should block the blend";
  std::vector<int> stops;
  const Trajectory safe = TimeParameterizeCollisionFree(scene.collision_model(), {a, b, c}, timing, is_free, &stops);
  ASSERT_EQ(stops, std::vector<int>{1});
  for (const auto& s : safe.Sample(500)) ASSERT_TRUE(scene.IsCollisionFree(s.q)) << s.t;
  EXPECT_TRUE(safe.Evaluate(safe.waypoint_times()[1]).q.isApprox(b, 1e-9));
  EXPECT_GT(safe.duration(), blended.duration());
}

}  // namespace
}  // namespace vsrrt
