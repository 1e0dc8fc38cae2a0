#include "vsrrt/planning/motion_planner.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/test/expect_error.h"
#include "vsrrt/planning/batch_collision_checker.h"
#include "vsrrt/planning/internal/batch_kernel.h"
#include "vsrrt/planning/test/planning_fixture.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/kinematic_chain.h"

namespace vsrrt {
namespace {

using test::BaxterCollision;
using test::Neutral;

// The wrist camera 0.26 m above the target box, looking down.
Pose GoalAboveTarget() { return test::LookingDown(0.66, 0.20, 0.15); }

PlanningScene TabletopScene() {
  PlanningScene scene(BaxterCollision());
  scene.SetObstacles(test::Tabletop());
  return scene;
}

PlanRequest PoseRequest(const Pose& goal, const std::string& group = "left_arm") {
  PlanRequest r;
  r.group = "left_arm";
  r.group = group;
  r.start = Neutral();
  r.goal_pose = goal;
  return r;
}

// Every waypoint valid and every segment free at the planner's resolution (whole-robot checks), and the
// unpadded robot free along every segment at a much finer resolution (the guarantee of resolution <=
// 2 x link padding).
void ExpectValidPath(const PlanningScene& scene, const PlanResult& r, double resolution = PlannerParams{}.motion_resolution_m) {
  ASSERT_GE(r.path.size(), 2u);
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    ASSERT_TRUE(scene.IsCollisionFree(r.path[i])) << "waypoint " << i << ": " << scene.CheckCollision(r.path[i]).Describe();
    EXPECT_NO_THROW(scene.CheckConfiguration(r.path[i], "waypoint", 1e-9));
  }
  for (std::size_t i = 1; i < r.path.size(); ++i)
    ASSERT_TRUE(scene.IsMotionFree(r.path[i - 1], r.path[i], resolution)) << "segment " << i;
  if (scene.collision_model().params().link_padding < resolution / 2) return;
  CollisionModelParams bare = scene.collision_model().params();
  bare.link_padding = 0;
  PlanningScene truth(scene.collision_model().description(), bare);
  std::vector<CollisionObject> objects = scene.obstacles();
  for (auto& o : objects) o.padding = 0;
  truth.SetObstacles(objects);
  for (std::size_t i = 1; i < r.path.size(); ++i)
    ASSERT_TRUE(truth.IsMotionFree(r.path[i - 1], r.path[i], 0.002)) << "unpadded, segment " << i;
}

class EveryPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPlanner, ReachesAPoseAboveTheTarget) {
  const PlanningScene scene = TabletopScene();
  PlannerParams params;
  params.planner = GetParam();
  params.seed = 1;
  // Asymptotically optimal planners spend their whole budget: keep it short in tests.
  params.time_limit_s = GetParam().find("star") != std::string::npos ? 0.25 : 2.0;
  const PlanRequest request = PoseRequest(GoalAboveTarget());
  const PlanResult r = Plan(scene, request, params);
  ASSERT_EQ(r.status, PlanStatus::kSuccess) << to_string(r.status) << ": " << r.message;
  EXPECT_EQ(r.planner, GetParam());
  EXPECT_TRUE(r.path.front().isApprox(request.start, 1e-12));
  ExpectValidPath(scene, r);
  const Pose X_end = scene.collision_model().LinkPose(r.path.back(), scene.robot().LinkIndex("left_hand_camera"));
  EXPECT_LT(PositionError(X_end, GoalAboveTarget()), 1e-6);
  EXPECT_LT(OrientationError(X_end, GoalAboveTarget()), 1e-6);
  // Only the left arm moves.
  for (const auto& q : r.path)
    for (int k = 0; k < q.size(); ++k)
      if (std::find(r.joints.begin(), r.joints.end(), k) == r.joints.end()) {
        EXPECT_EQ(q[k], request.start[k]);
      }
  EXPECT_LE(r.path_length_rad, r.raw_path_length_rad + 1e-9);
  EXPECT_NEAR(r.path_length_rad, PathLength(r.path), 1e-12);
  EXPECT_GT(r.ee_path_length_m, 0.1);
  EXPECT_FALSE(r.goal_states.empty());
  EXPECT_GT(r.collision_checks, 0u);
}

INSTANTIATE_TEST_SUITE_P(Planners, EveryPlanner,
                         ::testing::Values("RRT", "RRTstar", "RRTConnect", "BalancedRRTConnect", "FastRRTConnect",
                                           "InformedRRTstar", "BITstar", "PRMstar"));

// The tip's path length: the same sum of chords as posing the whole robot at each sample (LinkPose); bad
// input named.
TEST(LinkPathLength, TheChordsOfTheLinksPathAtTheSamples) {
  const PlanningScene scene = TabletopScene();
  const RobotCollisionModel& m = scene.collision_model();
  const int tip = scene.robot().LinkIndex("left_hand_camera");
  std::mt19937_64 rng(4);
  std::vector<VectorX> path;
  for (int i = 0; i < 4; ++i) path.push_back(test::RandomConfiguration(scene.robot(), rng));
  const double resolution = 0.01;
  double expected = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil(m.MotionBound(path[i - 1], path[i]) / resolution)));
    for (int k = 1; k <= n; ++k) {
      const VectorX a = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k - 1) / n);
      const VectorX b = path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / n);
      expected += (m.LinkPose(b, tip).translation() - m.LinkPose(a, tip).translation()).norm();
    }
  }
  EXPECT_NEAR(LinkPathLength(m, path, tip, resolution), expected, 1e-9 * expected);
  EXPECT_THROW(LinkPathLength(m, {VectorX::Zero(3), VectorX::Zero(3)}, tip), Error);
  EXPECT_THROW(LinkPathLength(m, path, -1), Error);
}

TEST(Plan, SameSeedSamePath) {
  const PlanningScene scene = TabletopScene();
  for (const std::string planner : {"RRTConnect", "BalancedRRTConnect", "FastRRTConnect", "RRT"}) {
    PlannerParams params;
    params.planner = planner;
    params.seed = 42;
    const PlanResult a = Plan(scene, PoseRequest(GoalAboveTarget()), params);
    const PlanResult b = Plan(scene, PoseRequest(GoalAboveTarget()), params);
    ASSERT_TRUE(a.ok()) << a.message;
    ASSERT_TRUE(b.ok()) << b.message;
    ASSERT_EQ(a.raw_path.size(), b.raw_path.size()) << planner;
    for (std::size_t i = 0; i < a.raw_path.size(); ++i) EXPECT_EQ(a.raw_path[i], b.raw_path[i]) << planner;
    ASSERT_EQ(a.path.size(), b.path.size());
    for (std::size_t i = 0; i < a.path.size(); ++i) EXPECT_EQ(a.path[i], b.path[i]) << planner;
  }
}

// The kernel's verdicts are the same on every SIMD target, so FastRRTConnect's path is too.
TEST(Plan, FastRrtConnectSamePathOnEverySimdTarget) {
  PlanningScene scene = TabletopScene();
  // A wall between the neutral hand and the goal: no straight motion, the trees must grow.
  scene.AddObstacle(MakeBox("wall", Vector3(0.4, 0.02, 0.4), MakePose(Vector3(0.66, 0.45, 0.2))));
  ASSERT_EQ(BatchCollisionChecker::WhyNotVectorized(scene), "");
  PlannerParams params;
  params.planner = "FastRRTConnect";
  params.seed = 7;
  // Simplification stops at its rounds, not at its time budget (the emulated targets are slow, and a
  // loaded machine slower still: a budget that runs out cuts the shortcuts at a different place).
  params.simplify_time_s = 60;
  std::vector<PlanResult> results;
  for (std::int64_t target : internal::BatchTargets()) {
    internal::UseBatchTargetForTest(target);
    results.push_back(Plan(scene, PoseRequest(GoalAboveTarget()), params));
    ASSERT_TRUE(results.back().ok()) << results.back().message;
  }
  internal::UseBatchTargetForTest(0);
  ASSERT_GE(results.size(), 2u);
  EXPECT_GT(results[0].raw_path.size(), 2u);
  ExpectValidPath(scene, results[0]);
  for (std::size_t t = 1; t < results.size(); ++t) {
    EXPECT_EQ(results[t].raw_path, results[0].raw_path) << "target " << t;
    EXPECT_EQ(results[t].path, results[0].path) << "target " << t;
  }
}

TEST(Plan, FastRrtConnectParameters) {
  const PlanningScene scene = TabletopScene();
  PlannerParams params;
  params.planner = "FastRRTConnect";
  params.planner_params = {{"larger_tree_period", "10"}, {"range", "0.3"}};
  EXPECT_TRUE(Plan(scene, PoseRequest(GoalAboveTarget()), params).ok());
  params.planner_params = {{"goal_bias", "0.1"}};
  EXPECT_THROW_WITH(Plan(scene, PoseRequest(GoalAboveTarget()), params), "has no parameter 'goal_bias'");
  params.planner_params = {{"range", "-1"}};
  EXPECT_THROW_WITH(Plan(scene, PoseRequest(GoalAboveTarget()), params), "does not accept the value '-1'");
  params.planner_params = {};
  params.collision_backend = CollisionBackend::kFclPrimitives;
  EXPECT_THROW_WITH(Plan(scene, PoseRequest(GoalAboveTarget()), params), "sphere checker only");
}

// Joint values of a collision-free IK solution of `arm` for the camera pose X_WC (all arms at Neutral otherwise).
std::map<std::string, double> IkGoal(const PlanningScene& scene, const std::string& arm, const Pose& X_WC) {
  const RobotModel& robot = scene.robot();
  const KinematicChain chain(robot, "base", arm + "_hand_camera");
  IkOptions options;
  options.seed = 5;
  for (const IkResult& s : SolveIkMany(chain, X_WC, 8, options).solutions) {
    VectorX q = Neutral();
    for (int i = 0; i < chain.num_joints(); ++i) q[chain.movable_indices()[i]] = s.q[i];
    if (!scene.IsCollisionFree(q)) continue;
    std::map<std::string, double> goal;
    for (int i = 0; i < chain.num_joints(); ++i) goal[chain.joint_names()[i]] = s.q[i];
    return goal;
  }
  ADD_FAILURE() << "no collision-free IK solution for " << arm;
  return {};
}

TEST(Plan, JointGoalForBothArmsAroundAnObstacle) {
  PlanningScene scene = TabletopScene();
  const RobotModel& robot = scene.robot();
  scene.AddObstacle(MakeCylinder("pillar", 0.04, 0.5, MakePose(Vector3(0.75, 0.0, 0.06))));
  // Both cameras looking down over the table, on either side of a pillar.
  PlanRequest r;
  r.group = "left_arm";
  r.group = "both_arms";
  r.start = Neutral();
  r.goal_joints = IkGoal(scene, "left", test::LookingDown(0.75, 0.25, 0.15));
  for (const auto& [name, value] : IkGoal(scene, "right", test::LookingDown(0.75, -0.25, 0.15))) r.goal_joints[name] = value;
  r.goal_joints.erase("left_w2");  // not named: keeps its start value
  ASSERT_EQ(r.goal_joints.size(), 13u);
  PlannerParams params;
  params.seed = 3;
  const PlanResult result = Plan(scene, r, params);
  ASSERT_TRUE(result.ok()) << to_string(result.status) << ": " << result.message;
  EXPECT_EQ(result.joints.size(), 14u);
  ExpectValidPath(scene, result);
  EXPECT_DOUBLE_EQ(result.path.back()[test::Q(robot, "right_e1")], r.goal_joints.at("right_e1"));
  EXPECT_DOUBLE_EQ(result.path.back()[test::Q(robot, "left_w2")], r.start[test::Q(robot, "left_w2")]);
}

TEST(Plan, StartInCollisionNamesLinkAndObstacle) {
  PlanningScene scene = TabletopScene();
  const Vector3 p = scene.collision_model().LinkPose(Neutral(), scene.robot().LinkIndex("left_wrist")).translation();
  scene.AddObstacle(MakeSphere("lamp", 0.04, p));
  const PlanResult r = Plan(scene, PoseRequest(GoalAboveTarget()));
  EXPECT_EQ(r.status, PlanStatus::kStartInCollision);
  EXPECT_NE(r.message.find("lamp"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("left_wrist"), std::string::npos) << r.message;
  ASSERT_TRUE(r.collision.in_collision);
  // The other arm's collisions count too (it is part of the start).
  PlanRequest right = PoseRequest(test::LookingDown(0.66, -0.2, 0.15), "right_arm");
  right.tip_link = "right_hand_camera";
  EXPECT_EQ(Plan(scene, right).status, PlanStatus::kStartInCollision);
}

TEST(Plan, GoalInCollisionForJointAndPoseGoals) {
  PlanningScene scene = TabletopScene();
  // A ball where the camera should go: every IK solution's hand is in it.
  scene.AddObstacle(MakeSphere("balloon", 0.08, GoalAboveTarget().translation()));
  const PlanResult pose = Plan(scene, PoseRequest(GoalAboveTarget()));
  EXPECT_EQ(pose.status, PlanStatus::kGoalInCollision) << pose.message;
  EXPECT_NE(pose.message.find("balloon"), std::string::npos) << pose.message;
  PlanRequest joints;
  joints.group = "left_arm";
  joints.group = "left_arm";
  joints.start = Neutral();
  joints.goal_joints = {{"left_s1", 0.9}};  // shoulder down: the hand meets the pedestal
  const PlanResult j = Plan(scene, joints);
  EXPECT_EQ(j.status, PlanStatus::kGoalInCollision);
  EXPECT_NE(j.message.find("pedestal"), std::string::npos) << j.message;
}

TEST(Plan, UnreachablePoseHasNoIkSolution) {
  const PlanningScene scene = TabletopScene();
  const PlanResult r = Plan(scene, PoseRequest(test::LookingDown(3.0, 0.2, 0.0)));
  EXPECT_EQ(r.status, PlanStatus::kNoIkSolution);
  EXPECT_NE(r.message.find("left_hand_camera"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("reaches"), std::string::npos) << r.message;
}

// The left arm at zero (straight forward) with its forearm and hand inside a tube closed at the far
// end and open at the elbow; the start outside. The forearm cannot leave the tube: pulling it back along
// the axis would need the elbow to move back, and any swing hits the walls.
std::vector<CollisionObject> TubeAroundStraightLeftArm(const RobotCollisionModel& m) {
  const RobotModel& robot = m.robot();
  const VectorX zero = VectorX::Zero(robot.num_movable());
  const Pose X_WM = m.LinkPose(zero, robot.LinkIndex("left_arm_mount"));
  std::vector<RigidTransform> X_WB;
  m.BodyPoses(zero.data(), &X_WB);
  const int e1 = m.bodies()[m.body_of_link(robot.LinkIndex("left_lower_elbow"))].joint;
  const int s0 = m.bodies()[m.body_of_link(robot.LinkIndex("left_upper_shoulder"))].joint;
  Vector3 lo = Vector3::Constant(1e9), hi = Vector3::Constant(-1e9);
  double upper_arm_end = -1e9;
  for (const auto& s : m.spheres()) {
    const Vector3 p_M = X_WM.inverse() * (X_WB[s.body] * s.p_BS);
    const double r = s.radius + m.params().link_padding;
    if (m.moves(e1, s.body)) {
      lo = lo.cwiseMin(p_M - Vector3::Constant(r + 0.03));
      hi = hi.cwiseMax(p_M + Vector3::Constant(r + 0.03));
    } else if (m.moves(s0, s.body)) {
      upper_arm_end = std::max(upper_arm_end, p_M.x() + r + 0.01);
    }
  }
  lo.x() = upper_arm_end;  // the open end, just past the upper arm
  const double t = 0.02;
  const auto wall = [&](const std::string& name, const Vector3& c_M, const Vector3& size) {
    Pose X = X_WM;
    X.translation() = X_WM * c_M;
    return MakeBox(name, size, X);
  };
  const Vector3 c = 0.5 * (lo + hi), e = hi - lo;
  return {wall("tube_top", Vector3(c.x(), c.y(), hi.z() + t / 2), Vector3(e.x(), e.y() + 2 * t, t)),
          wall("tube_bottom", Vector3(c.x(), c.y(), lo.z() - t / 2), Vector3(e.x(), e.y() + 2 * t, t)),
          wall("tube_left", Vector3(c.x(), hi.y() + t / 2, c.z()), Vector3(e.x(), t, e.z() + 2 * t)),
          wall("tube_right", Vector3(c.x(), lo.y() - t / 2, c.z()), Vector3(e.x(), t, e.z() + 2 * t)),
          wall("tube_cap", Vector3(hi.x() + t / 2, c.y(), c.z()), Vector3(t, e.y() + 2 * t, e.z() + 2 * t))};
}

TEST(Plan, DisconnectedGoalTimesOutOrIsApproximate) {
  PlanningScene scene(BaxterCollision());
  scene.SetObstacles(TubeAroundStraightLeftArm(scene.collision_model()));
  const RobotModel& robot = scene.robot();
  PlanRequest r;
  r.group = "left_arm";
  r.group = "left_arm";
  r.start = Neutral();
  r.start[test::Q(robot, "left_s0")] = 1.2;  // swung outwards, away from the tube
  for (const auto& name : MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm").joint_names) r.goal_joints[name] = 0.0;
  ASSERT_TRUE(scene.IsCollisionFree(r.start)) << scene.CheckCollision(r.start).Describe();
  VectorX goal = r.start;
  for (int k : MakePlanningGroup(robot, test::BaxterSrdf(), "left_arm").joints) goal[k] = 0;
  ASSERT_TRUE(scene.IsCollisionFree(goal)) << scene.CheckCollision(goal).Describe();
  PlannerParams params;
  // A budget over before the first iteration: nothing at all.
  params.time_limit_s = 1e-9;
  const PlanResult none = Plan(scene, r, params);
  EXPECT_EQ(none.status, PlanStatus::kTimeout) << none.message;
  EXPECT_TRUE(none.path.empty());
  // Tree planners keep the branch that came closest: approximate only.
  params.time_limit_s = 0.3;
  for (const std::string planner : {"RRT", "RRTConnect", "BalancedRRTConnect"}) {
    params.planner = planner;
    // The goal tree cannot grow here; by default the balanced planner then grows the start tree only every
    // 1000th iteration: alternate instead, so that the start tree gets far within the short budget.
    if (planner == "BalancedRRTConnect") params.planner_params["larger_tree_period"] = "2";
    const PlanResult tree = Plan(scene, r, params);
    EXPECT_EQ(tree.status, PlanStatus::kApproximateOnly) << planner << ": " << tree.message;
    EXPECT_GT(tree.goal_distance_rad, 0.1);
    ASSERT_FALSE(tree.path.empty());
    EXPECT_TRUE(tree.path.front().isApprox(r.start, 1e-12)) << planner;
    EXPECT_FALSE(tree.ok());
  }
}

TEST(Plan, StartOutsideLimitsIsInvalidInput) {
  const PlanningScene scene = TabletopScene();
  PlanRequest r = PoseRequest(GoalAboveTarget());
  r.start[test::Q(scene.robot(), "left_e1")] = -0.5;  // limit -0.05
  const PlanResult result = Plan(scene, r);
  EXPECT_EQ(result.status, PlanStatus::kInvalidInput);
  EXPECT_NE(result.message.find("left_e1"), std::string::npos) << result.message;
  PlanRequest j;
  j.group = "left_arm";
  j.start = Neutral();
  j.goal_joints = {{"left_w1", 2.5}};  // limit 2.094
  EXPECT_EQ(Plan(scene, j).status, PlanStatus::kInvalidInput);
}

TEST(Plan, MalformedRequestsThrowNamingTheValue) {
  const PlanningScene scene = TabletopScene();
  const auto expect_error = [&](const PlanRequest& r, const PlannerParams& p, const std::string& needle) {
    try {
      Plan(scene, r, p);
      FAIL() << "expected an error mentioning " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const PlanRequest ok = PoseRequest(GoalAboveTarget());
  PlannerParams p;
  p.planner = "RRTfast";
  expect_error(ok, p, "RRTfast");
  p = {};
  p.planner_params = {{"no_such_param", "1"}};
  expect_error(ok, p, "no_such_param");
  p = {};
  p.time_limit_s = -1;
  expect_error(ok, p, "time_limit_s");
  p = {};
  PlanRequest r = ok;
  r.group = "arms";
  expect_error(r, p, "arms");
  r = ok;
  r.start = VectorX::Zero(3);
  expect_error(r, p, "3 joint values");
  r = ok;
  r.start[2] = NAN;
  expect_error(r, p, "not finite");
  r = ok;
  r.goal_pose->translation().x() = NAN;
  expect_error(r, p, "goal pose");
  r = ok;
  r.goal_joints = {{"left_s0", 0.1}};
  expect_error(r, p, "exactly one goal");
  r.goal_pose.reset();
  r.goal_joints = {{"left_elbow", 0.1}};
  expect_error(r, p, "left_elbow");
  r.goal_joints = {{"right_s0", 0.1}};
  expect_error(r, p, "not in group");
  r.goal_joints = {{"left_s0", NAN}};
  expect_error(r, p, "left_s0");
  r = ok;
  r.tip_link = "right_hand";
  expect_error(r, p, "right_hand");
}

TEST(Plan, MoveItPlannerIdsParametersAndTheFclBackend) {
  const PlanningScene scene = TabletopScene();
  PlannerParams p;
  p.planner = "RRTConnectkConfigDefault";
  p.planner_params = {{"range", "0.8"}};
  p.collision_backend = CollisionBackend::kFclPrimitives;
  const PlanResult r = Plan(scene, PoseRequest(GoalAboveTarget()), p);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.planner, "RRTConnect");
  ExpectValidPath(scene, r);
  const auto j = ToJson(r, scene.robot());
  EXPECT_EQ(j["status"], "success");
  EXPECT_EQ(j["waypoints"].size(), r.path.size());
  EXPECT_EQ(j["joint_names"][0], "left_s0");
  const std::vector<std::string> names = PlannerNames();
  for (const std::string n : {"RRT", "RRTstar", "RRTConnect", "BalancedRRTConnect", "InformedRRTstar", "BITstar", "PRMstar"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(Plan, ParamsFromYaml) {
  const PlannerParams p = ParsePlannerParams(
      YAML::Load("{planner: RRTstar, time_limit_s: 0.5, seed: 7, collision_backend: fcl_spheres, "
                 "planner_params: {range: 0.3}}"),
      "plan.yaml");
  EXPECT_EQ(p.planner, "RRTstar");
  EXPECT_DOUBLE_EQ(p.time_limit_s, 0.5);
  EXPECT_EQ(p.seed, 7);
  EXPECT_EQ(p.collision_backend, CollisionBackend::kFclSpheres);
  EXPECT_EQ(p.planner_params.at("range"), "0.3");
  EXPECT_EQ(ToJson(p)["collision_backend"], "fcl_spheres");
  EXPECT_THROW(ParsePlannerParams(YAML::Load("{collision_backend: bullet}"), "plan.yaml"), Error);
}

}  // namespace
}  // namespace vsrrt
