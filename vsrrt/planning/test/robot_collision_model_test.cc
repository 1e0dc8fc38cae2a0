#include "vsrrt/planning/robot_collision_model.h"

#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/planning/test/planning_fixture.h"

namespace vsrrt {
namespace {

using test::Baxter;
using test::BaxterCollision;

// A uniformly random point inside a primitive (shape frame).
Vector3 RandomPointIn(const Shape& s, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  switch (s.type) {
    case ShapeType::kBox: return Vector3(u(rng) * s.size.x() / 2, u(rng) * s.size.y() / 2, u(rng) * s.size.z() / 2);
    case ShapeType::kCylinder: {
      Vector3 p;
      do p = Vector3(u(rng), u(rng), 0);
      while (p.squaredNorm() > 1);
      return Vector3(p.x() * s.size[0], p.y() * s.size[0], u(rng) * s.size[1] / 2);
    }
    case ShapeType::kSphere: {
      Vector3 p;
      do p = Vector3(u(rng), u(rng), u(rng));
      while (p.squaredNorm() > 1);
      return p * s.size[0];
    }
    case ShapeType::kMesh: break;  // this Baxter has primitives only
  }
  return Vector3::Zero();
}

TEST(RobotCollisionModel, SpheresCoverEveryLinkPrimitive) {
  const RobotCollisionModel& m = *BaxterCollision();
  const RobotModel& robot = m.robot();
  std::mt19937_64 rng(3);
  int checked = 0;
  for (int l = 0; l < static_cast<int>(robot.links().size()); ++l) {
    const int b = m.body_of_link(l);
    for (const Shape& shape : robot.links()[l].collision) {
      const RigidTransform X_BS = m.X_BL(l) * RigidTransform::FromPose(shape.X_LS);
      // Random interior points and the corners / rims (the hardest to cover).
      std::vector<Vector3> points;
      for (int i = 0; i < 300; ++i) points.push_back(RandomPointIn(shape, rng));
      if (shape.type == ShapeType::kBox)
        for (int c = 0; c < 8; ++c)
          points.push_back(Vector3((c & 1 ? 0.5 : -0.5) * shape.size.x(), (c & 2 ? 0.5 : -0.5) * shape.size.y(),
                                   (c & 4 ? 0.5 : -0.5) * shape.size.z()));
      if (shape.type == ShapeType::kCylinder)
        for (int c = 0; c < 16; ++c)
          points.push_back(Vector3(shape.size[0] * std::cos(c * M_PI / 4), shape.size[0] * std::sin(c * M_PI / 4),
                                   (c < 8 ? 0.5 : -0.5) * shape.size[1]));
      for (const Vector3& p_S : points) {
        const Vector3 p_B = X_BS * p_S;
        bool covered = false;
        for (int s = m.bodies()[b].sphere_begin; s < m.bodies()[b].sphere_end && !covered; ++s)
          covered = (m.spheres()[s].p_BS - p_B).norm() <= m.spheres()[s].radius + 1e-9;
        ASSERT_TRUE(covered) << "link " << robot.links()[l].name << " point " << ToString(p_S);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(RobotCollisionModel, BodyPosesMatchTheRobotModel) {
  const RobotCollisionModel& m = *BaxterCollision();
  const RobotModel& robot = m.robot();
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const VectorX q = test::RandomConfiguration(robot, rng);
    const std::vector<Pose> expected = robot.LinkPoses(q);
    for (int l = 0; l < static_cast<int>(robot.links().size()); ++l) {
      const Pose X = m.LinkPose(q, l);
      ASSERT_LT((X.matrix() - expected[l].matrix()).cwiseAbs().maxCoeff(), 1e-12) << robot.links()[l].name;
    }
  }
}

TEST(RobotCollisionModel, MotionBoundIsConservative) {
  const RobotCollisionModel& m = *BaxterCollision();
  const RobotModel& robot = m.robot();
  std::mt19937_64 rng(7);
  std::vector<RigidTransform> X0, X1;
  double ratio = 0;  // mean of bound / (sum over all joints)
  for (int trial = 0; trial < 200; ++trial) {
    const VectorX q0 = test::RandomConfiguration(robot, rng);
    // Short motions: the bound applies to the straight joint-space segment.
    const VectorX q1 = q0 + 0.2 * (test::RandomConfiguration(robot, rng) - q0);
    const double bound = m.MotionBound(q0, q1);
    // The path length of every sphere centre and of the farthest point of its surface (the centre's
    // path plus the radius times the rotation angle, bounded by summing the steps' motions).
    std::vector<double> moved(m.spheres().size(), 0.0);
    const int n = 20;
    for (int k = 1; k <= n; ++k) {
      m.BodyPoses(VectorX(q0 + (q1 - q0) * (k - 1.0) / n).data(), &X0);
      m.BodyPoses(VectorX(q0 + (q1 - q0) * (static_cast<double>(k) / n)).data(), &X1);
      for (std::size_t i = 0; i < m.spheres().size(); ++i) {
        const CollisionSphere& s = m.spheres()[i];
        const double turn = Eigen::AngleAxisd(X0[s.body].R.transpose() * X1[s.body].R).angle();
        moved[i] += (X1[s.body] * s.p_BS - X0[s.body] * s.p_BS).norm() + s.radius * turn;
      }
    }
    const double most = *std::max_element(moved.begin(), moved.end());
    EXPECT_LE(most, bound + 1e-12);
    // Both arms move: the bound is one arm's (the larger), about half the sum over all 14 joints.
    double sum = 0;
    for (int k = 0; k < m.num_joints(); ++k) sum += std::abs(q1[k] - q0[k]) * m.lever_arm(k);
    EXPECT_LE(bound, sum + 1e-12);
    ratio += bound / sum / 200;
    EXPECT_GT(most, 0.1 * bound);  // and not loose by an order of magnitude
  }
  EXPECT_LT(ratio, 0.8) << "two arms: the bound is one arm's sum";
  for (int k = 0; k < m.num_joints(); ++k) EXPECT_GT(m.lever_arm(k), 0.2);
  EXPECT_GE(m.joint_chains().size(), 2u);  // the two arms at least
}

TEST(RobotCollisionModel, AcmAllowsAdjacentAndKeepsArmsChecked) {
  const RobotCollisionModel& m = *BaxterCollision();
  const RobotModel& robot = m.robot();
  const auto body = [&](const std::string& link) { return m.body_of_link(robot.LinkIndex(link)); };
  EXPECT_EQ(m.allowed(body("left_upper_shoulder"), body("left_lower_shoulder")), AllowedReason::kAdjacent);
  EXPECT_EQ(m.allowed(body("left_upper_shoulder"), body("torso")), AllowedReason::kAdjacent);
  EXPECT_EQ(m.allowed(body("left_wrist"), body("left_gripper_base")), AllowedReason::kSameBody);
  EXPECT_EQ(m.allowed(body("left_hand"), body("right_hand")), AllowedReason::kChecked);
  EXPECT_EQ(m.allowed(body("left_hand"), body("torso")), AllowedReason::kChecked);
  EXPECT_EQ(m.allowed(body("left_wrist"), body("left_upper_shoulder")), AllowedReason::kChecked);
  EXPECT_GT(m.num_checked_pairs(), 40);
  // The ACM is symmetric, and the home configuration is free of checked self-collisions.
  for (int a = 0; a < static_cast<int>(m.bodies().size()); ++a)
    for (int b = 0; b < static_cast<int>(m.bodies().size()); ++b) EXPECT_EQ(m.allowed(a, b), m.allowed(b, a));
  PlanningScene scene(BaxterCollision());
  EXPECT_TRUE(scene.IsCollisionFree(m.HomeConfiguration())) << scene.CheckCollision(m.HomeConfiguration()).Describe();
  EXPECT_TRUE(scene.IsCollisionFree(test::Neutral())) << scene.CheckCollision(test::Neutral()).Describe();
}

TEST(RobotCollisionModel, ArmsFoldedIntoEachOtherCollide) {
  const RobotModel& robot = *Baxter();
  PlanningScene scene(BaxterCollision());
  // Both arms swung inwards towards the front of the torso until the hands meet.
  VectorX q = test::Neutral();
  q[test::Q(robot, "left_s0")] = -1.0;
  q[test::Q(robot, "right_s0")] = 1.0;
  q[test::Q(robot, "left_s1")] = 0.0;
  q[test::Q(robot, "right_s1")] = 0.0;
  q[test::Q(robot, "left_e1")] = 0.0;
  q[test::Q(robot, "right_e1")] = 0.0;
  q[test::Q(robot, "left_w1")] = 0.0;
  q[test::Q(robot, "right_w1")] = 0.0;
  const CollisionReport report = scene.CheckCollision(q);
  ASSERT_TRUE(report.in_collision);
  bool arm_arm = false;
  for (const auto& c : report.contacts)
    arm_arm |= !c.with_obstacle && c.link.rfind("left", 0) == 0 && c.other.rfind("right", 0) == 0;
  arm_arm |= std::any_of(report.contacts.begin(), report.contacts.end(), [](const CollisionContact& c) {
    return !c.with_obstacle && c.link.rfind("right", 0) == 0 && c.other.rfind("left", 0) == 0;
  });
  EXPECT_TRUE(arm_arm) << report.Describe();
}

TEST(RobotCollisionModel, ParamsFromYamlAndValidation) {
  const YAML::Node node = YAML::Load(
      "{link_padding: 0.02, self_padding: 0.005, acm_samples: 10, allowed_links: [[left_hand, right_hand]]}");
  const CollisionModelParams p = ParseCollisionModelParams(node, "test.yaml");
  EXPECT_DOUBLE_EQ(p.link_padding, 0.02);
  EXPECT_DOUBLE_EQ(p.self_padding, 0.005);
  EXPECT_EQ(p.acm_samples, 10);
  ASSERT_EQ(p.allowed_links.size(), 1u);
  const RobotCollisionModel m(Baxter(), p);
  const RobotModel& robot = *Baxter();
  // The hands share their bodies with the wrists and grippers: that body pair stays checked, minus the pair.
  const int lh = robot.LinkIndex("left_hand"), rh = robot.LinkIndex("right_hand");
  EXPECT_TRUE(m.link_allowed(lh, rh));
  EXPECT_TRUE(m.link_allowed(rh, lh));
  EXPECT_FALSE(m.link_allowed(lh, robot.LinkIndex("right_wrist")));
  EXPECT_EQ(m.allowed(m.body_of_link(lh), m.body_of_link(rh)), AllowedReason::kChecked);
  EXPECT_TRUE(m.has_link_exceptions(m.body_of_link(lh), m.body_of_link(rh)));
  // A pair of single-link bodies becomes a user-allowed body pair.
  CollisionModelParams q;
  q.acm_samples = 0;
  q.allowed_links = {{"left_upper_forearm", "right_upper_forearm"}};
  const RobotCollisionModel m2(test::BaxterDescription(), q);
  EXPECT_EQ(m2.allowed(m2.body_of_link(robot.LinkIndex("left_upper_forearm")),
                       m2.body_of_link(robot.LinkIndex("right_upper_forearm"))),
            AllowedReason::kUser);
  // The SRDF's disabled pairs: the shoulders against the torso box, not the wrist.
  EXPECT_TRUE(m2.link_allowed(robot.LinkIndex("left_lower_shoulder"), robot.LinkIndex("torso")));
  EXPECT_FALSE(m2.link_allowed(robot.LinkIndex("left_wrist"), robot.LinkIndex("torso")));
  CollisionModelParams no_srdf_pairs = q;
  no_srdf_pairs.srdf_disabled_collisions = false;
  const RobotCollisionModel m3(test::BaxterDescription(), no_srdf_pairs);
  EXPECT_FALSE(m3.link_allowed(robot.LinkIndex("left_lower_shoulder"), robot.LinkIndex("torso")));
  EXPECT_EQ(ToJson(p)["link_padding"].get<double>(), 0.02);

  EXPECT_THROW(ParseCollisionModelParams(YAML::Load("{link_padding: abc}"), "test.yaml"), Error);
  CollisionModelParams bad;
  bad.link_padding = -1;
  EXPECT_THROW(RobotCollisionModel(Baxter(), bad), Error);
  bad = {};
  bad.allowed_links = {{"left_hand", "no_such_link"}};
  try {
    RobotCollisionModel model(Baxter(), bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vsrrt
