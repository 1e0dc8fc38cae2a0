#include "vsrrt/perception/self_filter.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/perception/test/test_robot.h"

namespace vsrrt {
namespace {

TEST(SelfFilterTest, CapsuleSetMatchesBruteForceDistances) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Capsule> capsules;
  for (int k = 0; k < 6; ++k)
    capsules.push_back({Vector3(u(rng), u(rng), u(rng)), Vector3(u(rng), u(rng), u(rng)), 0.05 + 0.1 * std::abs(u(rng)), "l"});
  capsules.push_back({Vector3(0.5, 0.5, 0.5), Vector3(0.5, 0.5, 0.5), 0.2, "sphere"});
  const double padding = 0.03;
  const CapsuleSet set(capsules, padding);
  int inside = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3 p(u(rng), u(rng), u(rng));
    bool expected = false;
    for (const auto& c : capsules) expected = expected || c.SegmentDistance(p) <= c.radius + padding;
    // Skip points within float rounding of a surface.
    bool near_surface = false;
    for (const auto& c : capsules) near_surface = near_surface || std::abs(c.SegmentDistance(p) - c.radius - padding) < 1e-5;
    if (near_surface) continue;
    EXPECT_EQ(set.Contains(p.cast<float>()), expected) << p.transpose();
    inside += expected;
  }
  EXPECT_GT(inside, 1000);  // the test exercised both answers
  EXPECT_FALSE(CapsuleSet().Contains(Eigen::Vector3f::Zero()));
}

TEST(SelfFilterTest, ArmCapsulesCoverEveryArmCollisionShape) {
  const RobotModel& model = test::Baxter();
  const SelfFilterParams params = test::BaxterSelfFilter();
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    VectorX q(Eigen::Index(model.movable_joints().size()));
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      const Joint& j = model.joints()[model.movable_joints()[k]];
      q[k] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    const std::vector<Capsule> capsules = ArmCapsules(model, q, params);
    const CapsuleSet set(capsules, 1e-4);
    const std::vector<Pose> X_WL = model.LinkPoses(q);
    // Dense surface samples of the shapes of every link named left_* / right_* / *_gripper* / finger
    // below the arm mounts.
    int checked = 0;
    for (std::size_t l = 0; l < model.links().size(); ++l) {
      const std::string& name = model.links()[l].name;
      const bool arm = (name.rfind("left_", 0) == 0 || name.rfind("right_", 0) == 0 || name.find("gripper") != std::string::npos) &&
                       name.find("arm_mount") == std::string::npos;
      if (!arm) continue;
      for (const Shape& s : model.links()[l].collision) {
        const Pose X = X_WL[l] * s.X_LS;
        for (int k = 0; k < 200; ++k) {
          std::uniform_real_distribution<double> u(-0.5, 0.5);
          Vector3 p_S;
          if (s.type == ShapeType::kBox) {
            p_S = Vector3(u(rng), u(rng), u(rng)).cwiseProduct(s.size);
          } else if (s.type == ShapeType::kCylinder) {
            const double a = 2 * M_PI * (u(rng) + 0.5);
            p_S = Vector3(s.size.x() * std::cos(a), s.size.x() * std::sin(a), s.size.y() * u(rng));
          } else {
            p_S = Vector3(u(rng), u(rng), u(rng)).normalized() * s.size.x();
          }
          const Vector3 p = X * p_S;
          EXPECT_TRUE(set.Contains(p.cast<float>())) << name << " trial " << trial;
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 2000);
  }
}

// How far [m] the capsules reach along the hand's z axis beyond the hand link's origin.
double ReachAlongHand(const std::vector<Capsule>& capsules, const Pose& X_WH) {
  const Vector3 z = X_WH.linear().col(2);
  double reach = 0;
  for (const auto& c : capsules)
    for (const Vector3& p : {c.p0, c.p1}) reach = std::max(reach, (p - X_WH.translation()).dot(z) + c.radius);
  return reach;
}

TEST(SelfFilterTest, HandCapsulesHugTheFingers) {
  const RobotModel& model = test::Baxter();
  const VectorX q = test::ReachingOverTable(model);
  const Pose X_WH = model.LinkPoses(q)[*model.FindLink("left_hand")];
  SelfFilterParams per_link = test::BaxterSelfFilter();  // default: hand_link_capsules
  SelfFilterParams single = test::BaxterSelfFilter();
  single.hand_link_capsules = false;
  const auto a = ArmCapsules(model, q, per_link), b = ArmCapsules(model, q, single);
  std::vector<std::string> names;
  for (const auto& c : a) names.push_back(c.link);
  for (const char* link : {"left_hand", "left_gripper_base", "l_gripper_l_finger", "l_gripper_r_finger"})
    EXPECT_NE(std::find(names.begin(), names.end(), link), names.end()) << link;
  EXPECT_EQ(a.size(), b.size() + 6);  // three hand links per arm
  // The finger tips are 0.163 m along the hand's z: one capsule over the open hand reaches its radius
  // (the fingers' span, ~9 cm) beyond them, the per-link capsules a finger capsule's radius (3.3 cm).
  auto left = [](const std::vector<Capsule>& all) {
    std::vector<Capsule> out;
    for (const auto& c : all)
      if (c.link.rfind("left_", 0) == 0 || c.link.rfind("l_gripper", 0) == 0) out.push_back(c);
    return out;
  };
  const double tips = 0.163;
  EXPECT_LT(ReachAlongHand(left(a), X_WH) - tips, 0.04);
  EXPECT_GT(ReachAlongHand(left(b), X_WH) - tips, 0.08);
}

TEST(SelfFilterTest, CapsulesOverhangingTheNextJointStayThin) {
  // Baxter's upper arm and forearm cylinders are fixed to the short s1 -> e0 and e1 -> w0 links; their
  // capsules run along the cylinders instead of growing a radius as long as the overhang.
  const RobotModel& model = test::Baxter();
  const auto capsules = ArmCapsules(model, test::ReachingOverTable(model), test::BaxterSelfFilter());
  for (const auto& c : capsules) EXPECT_LT(c.radius, 0.13) << c.link;
}

TEST(SelfFilterTest, BadJointPositionsAndLinksThrow) {
  const RobotModel& model = test::Baxter();
  const SelfFilterParams params = test::BaxterSelfFilter();
  EXPECT_THROW(ArmCapsules(model, VectorX::Zero(3), params), Error);
  VectorX q = VectorX::Zero(Eigen::Index(model.movable_joints().size()));
  q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ArmCapsules(model, q, params), Error);
  SelfFilterParams bad = params;
  bad.arms = {{"base", "left_claw"}};
  try {
    ArmCapsules(model, VectorX::Zero(q.size()), bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("left_claw"), std::string::npos);
  }
  bad.arms = {{"left_hand", "base"}};
  EXPECT_THROW(ArmCapsules(model, VectorX::Zero(q.size()), bad), Error);
}

TEST(SelfFilterTest, FixedRadiiAndOverrides) {
  const RobotModel& model = test::Baxter();
  SelfFilterParams params = test::BaxterSelfFilter();
  params.radius_from_model = false;
  params.radius = 0.05;
  params.link_radius["left_wrist"] = 0.2;
  params.tip_extension = 0.1;
  const auto capsules = ArmCapsules(model, VectorX::Zero(Eigen::Index(model.movable_joints().size())), params);
  ASSERT_FALSE(capsules.empty());
  bool saw_wrist = false;
  for (const auto& c : capsules) {
    EXPECT_DOUBLE_EQ(c.radius, c.link == "left_wrist" ? 0.2 : 0.05) << c.link;
    saw_wrist = saw_wrist || c.link == "left_wrist";
    EXPECT_NE(c.link, "torso");
  }
  EXPECT_TRUE(saw_wrist);
  // The tip capsule reaches past the hand origin by the extension.
  const auto& tip = capsules[capsules.size() / 2 - 1];
  EXPECT_EQ(tip.link, "left_hand");
  EXPECT_GE((tip.p1 - tip.p0).norm(), 0.1);
}

}  // namespace
}  // namespace vsrrt
