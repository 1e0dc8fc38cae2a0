#include "vsrrt/planning/moveit_io.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/moveit_problem.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

constexpr const char* kScene = R"(
name: little_shelf
robot_state:
  joint_state:
    name: [left_s0, l_gripper_l_finger_joint]
    position: [0.1, 0.02]
allowed_collision_matrix:
  entry_names: [left_hand, torso, no_such_link]
  entry_values:
    - [false, true, true]
    - [true, false, false]
    - [true, false, false]
world:
  collision_objects:
    - id: can
      header: {frame_id: world}
      primitives:
        - type: cylinder
          dimensions: [0.14, 0.03]
      primitive_poses:
        - position: [1.0, 0.2, 0.1]
          orientation: [0, 0, 0, 1]
    - id: shelf
      pose: {position: {x: 1.0, y: 0.0, z: 0.0}, orientation: {x: 0, y: 0, z: 0.7071067811865476, w: 0.7071067811865476}}
      primitives:
        - {type: box, dimensions: [1.2, 1.0, 0.04]}
        - {type: sphere, dimensions: [0.05]}
      primitive_poses:
        - {position: [0.1, 0, 0.3], orientation: [0, 0, 0, 1]}
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
)";

TEST(MoveItIo, ParsesPrimitivesAndComposesPoses) {
  const MoveItScene scene = ParseMoveItScene(YAML::Load(kScene), "scene.yaml", 0.01);
  EXPECT_EQ(scene.name, "little_shelf");
  ASSERT_EQ(scene.obstacles.size(), 3u);
  const CollisionObject& can = scene.obstacles[0];
  EXPECT_EQ(can.name, "can");
  EXPECT_EQ(can.type, ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(can.size[0], 0.03);  // radius
  EXPECT_DOUBLE_EQ(can.size[1], 0.14);  // length (MoveIt: [height, radius])
  EXPECT_DOUBLE_EQ(can.padding, 0.01);
  EXPECT_TRUE(can.X_WO.translation().isApprox(Vector3(1.0, 0.2, 0.1)));
  const CollisionObject& board = scene.obstacles[1];
  EXPECT_EQ(board.name, "shelf/0");
  EXPECT_EQ(board.type, ShapeType::kBox);
  // Object pose (yaw 90 deg at x = 1) composed with the primitive pose (0.1 along the object's x).
  EXPECT_TRUE(board.X_WO.translation().isApprox(Vector3(1.0, 0.1, 0.3), 1e-12)) << ToString(board.X_WO);
  EXPECT_NEAR(board.X_WO.linear()(1, 0), 1.0, 1e-12);
  EXPECT_EQ(scene.obstacles[2].type, ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(scene.obstacles[2].size[0], 0.05);
  EXPECT_DOUBLE_EQ(scene.robot_state.at("left_s0"), 0.1);
  ASSERT_EQ(scene.allowed_collisions.size(), 2u);
  const auto ours = AllowedLinksIn(scene, *test::Baxter());
  ASSERT_EQ(ours.size(), 1u);
  EXPECT_EQ(ours[0], (std::pair<std::string, std::string>{"left_hand", "torso"}));
}

TEST(MoveItIo, NotAPlanningSceneIsNamed) {
  const auto expect_error = [](const std::string& yaml, const std::string& needle) {
    try {
      ParseMoveItScene(YAML::Load(yaml), "thing.yaml");
      FAIL() << yaml;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("thing.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("group_name: both_arms\ngoal_constraints: []", "not a MoveIt PlanningScene");
  expect_error("[1, 2, 3]", "not a MoveIt PlanningScene");
  expect_error("world: {collision_objects: [{id: c, primitives: [{type: cone, dimensions: [1, 1]}], "
               "primitive_poses: [{position: [0, 0, 0]}]}]}",
               "cone");
  expect_error("world: {collision_objects: [{id: b, primitives: [{type: box, dimensions: [1, 1]}], "
               "primitive_poses: [{position: [0, 0, 0]}]}]}",
               "3 dimensions");
  expect_error("world: {collision_objects: [{id: b, header: {frame_id: left_hand}, primitives: [{type: sphere, "
               "dimensions: [1]}], primitive_poses: [{position: [0, 0, 0]}]}]}",
               "left_hand");
  expect_error("world: {collision_objects: [{id: m, meshes: [{vertices: []}]}]}", "meshes");
  expect_error("world: {collision_objects: [{id: b, primitives: [{type: box, dimensions: [1, 1, 1]}], "
               "primitive_poses: [{position: [0, x, 0]}]}]}",
               "not a number");
  EXPECT_THROW(LoadMoveItScene("/nonexistent/scene.yaml"), Error);
}

// Issue 11: nodes of the wrong kind were yaml-cpp exceptions (exit 3, "internal error"); they are bad input
// naming the field.
// Expects `parse` (ParseMoveItScene or ParseMoveItRequest) of `yaml` to throw "kinds.yaml: `needle`...".
template <typename Parse>
void ExpectKindError(Parse parse, const std::string& yaml, const std::string& needle) {
  try {
    parse(YAML::Load(yaml), "kinds.yaml");
    FAIL() << yaml;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kinds.yaml: " + needle), std::string::npos) << e.what();
  }
}

TEST(MoveItIo, NodesOfTheWrongKindNameTheirField) {
  const auto expect_error = [](const std::string& yaml, const std::string& needle) {
    ExpectKindError([](const YAML::Node& n, const std::string& c) { return ParseMoveItScene(n, c); }, yaml, needle);
  };
  expect_error("world: {collision_objects: [42]}", "collision_objects[0]: must be a map of fields, got '42'");
  expect_error("world: {collision_objects: [{id: b, primitives: [box], primitive_poses: [{}]}]}",
               "collision_objects[0] ('b').primitives[0]: must be a map of fields, got 'box'");
  expect_error("world: {collision_objects: [{id: b, primitives: [{type: [box], dimensions: [1, 1, 1]}], "
               "primitive_poses: [{}]}]}",
               "collision_objects[0] ('b').primitives[0].type: expected a name (text), got '[box]'");
  expect_error("world: {collision_objects: [{id: [b]}]}", "collision_objects[0].id: expected a name (text)");
  expect_error("world: {collision_objects: [{id: b, header: 5}]}", "collision_objects[0] ('b').header: must be a map");
  expect_error("name: {a: 1}\nworld: {collision_objects: []}", "name: expected a name (text)");
  expect_error("robot_state: 3\nworld: {collision_objects: []}", "robot_state: must be a map");
  expect_error("robot_state: {joint_state: {name: [[a]], position: [1]}}\nworld: {collision_objects: []}",
               "robot_state.name[0]: expected a name (text)");
  const auto expect_request_error = [](const std::string& yaml, const std::string& needle) {
    ExpectKindError(ParseMoveItRequest, yaml, needle);
  };
  expect_request_error("group_name: a\ngoal_constraints: [7]", "goal_constraints[0]: must be a map");
  expect_request_error("group_name: a\ngoal_constraints: [{joint_constraints: [x]}]",
                       "goal_constraints[0].joint_constraints[0]: must be a map");
  expect_request_error("group_name: a\nstart_state: []\ngoal_constraints: [{}]", "start_state: must be a map");
  expect_request_error("group_name: [a]\ngoal_constraints: [{}]", "field 'group_name' has an invalid value");
}

TEST(MoveItIo, RequestToPlanRequest) {
  const MoveItRequest r = ParseMoveItRequest(YAML::Load(R"(
group_name: left_arm
planner_id: RRTConnectkConfigDefault
allowed_planning_time: 5
start_state:
  joint_state:
    name: [left_s1, l_gripper_l_finger_joint, virtual_joint_x]
    position: [-0.5, 0.02, 1.0]
goal_constraints:
  - joint_constraints:
      - {joint_name: left_s1, position: -0.3}
      - {position: 0.8, joint_name: left_e1}
)"),
                                             "req.yaml");
  EXPECT_EQ(r.group, "left_arm");
  EXPECT_EQ(r.planner_id, "RRTConnectkConfigDefault");
  EXPECT_DOUBLE_EQ(r.allowed_planning_time, 5);
  EXPECT_EQ(r.num_goal_constraints, 1);
  const RobotModel& robot = *test::Baxter();
  std::vector<std::string> ignored;
  const PlanRequest p = ToPlanRequest(r, robot, {{"left_s0", 0.2}}, &ignored);
  EXPECT_DOUBLE_EQ(p.start[test::Q(robot, "left_s0")], 0.2);   // from the scene's robot state
  EXPECT_DOUBLE_EQ(p.start[test::Q(robot, "left_s1")], -0.5);  // the request wins
  EXPECT_DOUBLE_EQ(p.goal_joints.at("left_e1"), 0.8);
  EXPECT_EQ(ignored, (std::vector<std::string>{"l_gripper_l_finger_joint", "virtual_joint_x"}));
  EXPECT_THROW(ParseMoveItRequest(YAML::Load("world: {collision_objects: []}"), "req.yaml"), Error);
  EXPECT_THROW(ParseMoveItRequest(YAML::Load("group_name: x\ngoal_constraints: [{position_constraints: []}]"), "r"),
               Error);
}

// The three MotionBenchMaker problems (bookshelf, both arms) with RRT-Connect, as MoveIt would set them up:
// the scene's ACM applies and the robot has no padding (MoveIt's default).
TEST(MoveItIo, MotionBenchMakerBaxterProblems) {
  const std::string dir = test::MbmDir();
  if (dir.empty()) GTEST_SKIP() << "shared data folder " << VSRRT_SHARED_DATA_DIR << "/mbm-baxter is missing";
  for (const std::string level : {"easy", "medium", "hard"}) {
    const MoveItScene ms = LoadMoveItScene(dir + "/" + level + "_scene0007.yaml");
    const MoveItRequest mr = LoadMoveItRequest(dir + "/" + level + "_request0007.yaml");
    EXPECT_EQ(mr.group, "both_arms");
    EXPECT_GE(ms.obstacles.size(), 10u);
    CollisionModelParams cp;
    cp.link_padding = 0;
    cp.allowed_links = AllowedLinksIn(ms, *test::Baxter());
    EXPECT_GT(cp.allowed_links.size(), 50u);
    // Our primitive torso box is wider than Baxter's torso meshes where the upper arm passes in front of
    // it: the easy and hard goals put left_upper_elbow_visual 3 cm / 1 mm into the box (FCL on the URDF
    // primitives agrees), while MoveIt's real geometry has them free. Allow that pair for these problems.
    cp.allowed_links.emplace_back("left_upper_elbow_visual", "torso");
    cp.allowed_links.emplace_back("right_upper_elbow_visual", "torso");
    PlanningScene scene(test::BaxterDescription(), cp);
    scene.SetObstacles(ms.obstacles);
    std::vector<std::string> ignored;
    const PlanRequest request = ToPlanRequest(mr, scene.robot(), ms.robot_state, &ignored);
    ASSERT_TRUE(scene.IsCollisionFree(request.start)) << level << ": " << scene.CheckCollision(request.start).Describe();
    PlannerParams params;
    params.planner = mr.planner_id;
    params.time_limit_s = level == "hard" ? 5 : 20;
    params.range = 0.25;
    params.motion_resolution_m = 0.03;
    params.seed = 1;
    const PlanResult result = Plan(scene, request, params);
    std::printf("[ mbm %s ] %s, planning %.1f ms, %zu waypoints, %.2f rad\n", level.c_str(),
                to_string(result.status).c_str(), 1e3 * result.planning_time_s, result.path.size(), result.path_length_rad);
    if (level == "hard") {
      // OMPL's RRTConnect starves the goal tree of this problem (its goal is in a pocket; see
      // BalancedPlanners.SolveTheMotionBenchMakerHardProblem): only a clean outcome is asked. An approximate path
      // begins at the start.
      EXPECT_TRUE(result.ok() || result.status == PlanStatus::kApproximateOnly || result.status == PlanStatus::kTimeout)
          << result.message;
      if (!result.path.empty()) {
        EXPECT_TRUE(result.path.front().isApprox(request.start, 1e-12));
      }
      continue;
    }
    ASSERT_TRUE(result.ok()) << level << ": " << to_string(result.status) << ": " << result.message;
    EXPECT_EQ(result.joints.size(), 14u);
    for (std::size_t i = 1; i < result.path.size(); ++i)
      ASSERT_TRUE(scene.IsMotionFree(result.path[i - 1], result.path[i], 0.03)) << level << " segment " << i;
  }
}

// The hard problem (both grippers between cans on the shelf), with the scene's own ACM only. OMPL's
// RRTConnect alternates its trees: the goal tree, whose extensions nearly all fail, stays at a few dozen
// states while the start tree grows to ~50,000 and the trees never meet (approximate only after 60 s).
// Growing the smaller tree each iteration solves it in about a second.
class BalancedPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(BalancedPlanners, SolveTheMotionBenchMakerHardProblem) {
  const std::string dir = test::MbmDir();
  if (dir.empty()) GTEST_SKIP() << "shared data folder " << VSRRT_SHARED_DATA_DIR << "/mbm-baxter is missing";
  const MoveItScene ms = LoadMoveItScene(dir + "/hard_scene0007.yaml");
  const MoveItRequest mr = LoadMoveItRequest(dir + "/hard_request0007.yaml");
  CollisionModelParams cp;
  cp.link_padding = 0;
  cp.allowed_links = AllowedLinksIn(ms, *test::Baxter());
  PlanningScene scene(test::BaxterDescription(), cp);
  scene.SetObstacles(ms.obstacles);
  const PlanRequest request = ToPlanRequest(mr, scene.robot(), ms.robot_state);
  PlannerParams params;
  params.planner = GetParam();
  params.time_limit_s = 60;  // a bound far above the ~0.5 s it needs; the test is about solving, not speed
  params.range = 0.25;
  params.motion_resolution_m = 0.03;
  params.seed = 1;
  const PlanResult result = Plan(scene, request, params);
  ASSERT_TRUE(result.ok()) << to_string(result.status) << ": " << result.message;
  EXPECT_EQ(result.planner, GetParam());
  ASSERT_EQ(result.joints.size(), 14u);
  EXPECT_TRUE(result.path.front().isApprox(request.start, 1e-12));
  const RobotModel& robot = scene.robot();
  for (const auto& [name, value] : request.goal_joints)
    EXPECT_NEAR(result.path.back()[test::Q(robot, name)], value, 1e-12) << name;
  for (std::size_t i = 1; i < result.raw_path.size(); ++i)
    ASSERT_TRUE(scene.IsMotionFree(result.raw_path[i - 1], result.raw_path[i], 0.03)) << "raw segment " << i;
  for (std::size_t i = 1; i < result.path.size(); ++i)
    ASSERT_TRUE(scene.IsMotionFree(result.path[i - 1], result.path[i], 0.03)) << "segment " << i;
}

// OMPL's BalancedRRTConnect, and FastRRTConnect (the same balanced trees without OMPL, on the SIMD checker).
INSTANTIATE_TEST_SUITE_P(MoveItIo, BalancedPlanners, ::testing::Values("BalancedRRTConnect", "FastRRTConnect"));

// OMPL 1.5's RRTConnect can hand back a branch of its goal tree as its approximate solution (it begins at
// the goal and ends `range` from it). At range 0.1 on the hard problem it does; Plan() must not report
// that as a path from the start.
TEST(MoveItIo, ApproximatePathsBeginAtTheStart) {
  const std::string dir = test::MbmDir();
  if (dir.empty()) GTEST_SKIP() << "shared data folder " << VSRRT_SHARED_DATA_DIR << "/mbm-baxter is missing";
  const MoveItScene ms = LoadMoveItScene(dir + "/hard_scene0007.yaml");
  const MoveItRequest mr = LoadMoveItRequest(dir + "/hard_request0007.yaml");
  CollisionModelParams cp;
  cp.link_padding = 0;
  cp.allowed_links = AllowedLinksIn(ms, *test::Baxter());
  PlanningScene scene(test::BaxterDescription(), cp);
  scene.SetObstacles(ms.obstacles);
  const PlanRequest request = ToPlanRequest(mr, scene.robot(), ms.robot_state);
  PlannerParams params;
  params.planner = "RRTConnect";
  params.time_limit_s = 1;
  params.range = 0.1;
  params.motion_resolution_m = 0.03;
  params.seed = 0;
  const PlanResult result = Plan(scene, request, params);
  if (result.status == PlanStatus::kApproximateOnly || result.ok()) {
    ASSERT_FALSE(result.path.empty());
    EXPECT_TRUE(result.path.front().isApprox(request.start, 1e-12)) << to_string(result.status);
  } else {
    EXPECT_EQ(result.status, PlanStatus::kTimeout) << result.message;
    EXPECT_TRUE(result.path.empty());
  }
}

// MoveIt's Baxter on a MotionBenchMaker problem whose goal the sphere covers refuse (the forearm
// cylinders' end spheres overlap by 2 mm; the exact cylinders do not touch): the path is planned on the
// spheres to a configuration near the goal and joined to the goal in the exact geometry, so it is valid
// there from the start to the very goal.
TEST(PlanSpheresThenExact, EscapesACoverRefusalThroughTheExactGeometry) {
  const std::string dir = test::MbmDir() + "/dev/bookshelf_tall_both_arms_easy_baxter";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << dir << " is missing";
  RobotDescriptionSource source;
  source.urdf = test::SharedData("baxter/baxter.urdf");
  source.srdf = test::SharedData("baxter/baxter.srdf");
  const RobotDescription baxter = LoadRobotDescription(source);
  const std::string scene = dir + "/scene0002.yaml", request = dir + "/request0002.yaml";
  const MoveItProblem spheres = LoadMoveItProblem(baxter, scene, request, MoveItSphereParams());
  const MoveItProblem exact = LoadMoveItProblem(baxter, scene, request, MoveItCollisionParams());
  PlannerParams params = MoveItPlannerParams(spheres.moveit_request);
  params.seed = 3;
  ASSERT_EQ(Plan(spheres.scene, spheres.request, params).status, PlanStatus::kGoalInCollision);
  bool used_exact = false;
  const PlanResult r = PlanSpheresThenExact(
      spheres.scene, [&]() -> const PlanningScene& { return exact.scene; }, spheres.request, params, &used_exact);
  ASSERT_TRUE(r.ok()) << to_string(r.status) << ": " << r.message;
  EXPECT_TRUE(used_exact);
  EXPECT_NE(r.message.find("off the goal, joined to the end in MoveIt's exact geometry"), std::string::npos) << r.message;
  EXPECT_TRUE(r.path.front().isApprox(spheres.request.start, 1e-12));
  const RobotModel& robot = *baxter.model;
  for (const auto& [name, value] : spheres.request.goal_joints)
    EXPECT_DOUBLE_EQ(r.path.back()[robot.movable_index(robot.JointIndex(name))], value) << name;
  EXPECT_FALSE(spheres.scene.IsCollisionFree(r.path.back()));
  for (std::size_t i = 1; i < r.path.size(); ++i)
    ASSERT_TRUE(exact.scene.IsMotionFree(r.path[i - 1], r.path[i], params.motion_resolution_m)) << "segment " << i;
  EXPECT_NEAR(r.path_length_rad, PathLength(r.path), 1e-12);
}

}  // namespace
}  // namespace vsrrt
