#include "vsrrt/robot/kinematic_error.h"

#include <algorithm>
#include <functional>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"
#include "vsrrt/robot/inverse_kinematics.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

using test::Baxter;

constexpr double kDeg = M_PI / 180;

std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

// Typical reaching configurations: the left camera looking down over the table.
const std::vector<VectorX>& TableTopConfigurations() {
  static const std::vector<VectorX> configurations = [] {
    const KinematicChain chain(Baxter(), "base", "left_hand_camera");
    std::vector<VectorX> qs;
    for (double x : {0.6, 0.7, 0.8})
      for (double y : {0.1, 0.3})
        for (double z : {-0.1, 0.05, 0.2}) {
          const IkResult r = SolveIk(chain, test::LookingDown(x, y, z), test::LeftReady());
          if (r.ok()) qs.push_back(r.q);
        }
    return qs;
  }();
  return configurations;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(KinematicErrorTest, DisabledIsTheNominalRobot) {
  KinematicErrorParams params = DefaultKinematicError();
  params.enabled = false;
  const RobotModel truth = ApplyKinematicError(Baxter(), params);
  const KinematicChain nominal(Baxter(), "base", "left_hand_camera"), true_chain(truth, "base", "left_hand_camera");
  for (const VectorX& q : TableTopConfigurations())
    EXPECT_EQ(nominal.ForwardKinematics(q).matrix(), true_chain.ForwardKinematics(q).matrix());
  EXPECT_EQ(truth.urdf_xml(), Baxter().urdf_xml());
  EXPECT_TRUE(ResolveKinematicError(Baxter(), params).joint_offsets.empty());
}

TEST(KinematicErrorTest, DefaultsPutTheHandOneToThreeCentimetresAndDegreesOff) {
  const std::vector<VectorX>& qs = TableTopConfigurations();
  ASSERT_EQ(qs.size(), 18u);
  const KinematicChain nominal(Baxter(), "base", "left_hand_camera");
  std::vector<double> position_cm, angle_deg;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    KinematicErrorParams params = DefaultKinematicError();
    params.seed = seed;
    const KinematicChain true_chain(ApplyKinematicError(Baxter(), params), "base", "left_hand_camera");
    std::vector<double> p, a;
    for (const VectorX& q : qs) {
      const Pose X_nominal = nominal.ForwardKinematics(q), X_true = true_chain.ForwardKinematics(q);
      p.push_back(PositionError(X_nominal, X_true) * 100);
      a.push_back(OrientationError(X_nominal, X_true) / kDeg);
    }
    position_cm.push_back(Median(p));
    angle_deg.push_back(Median(a));
  }
  const double p_median = Median(position_cm), a_median = Median(angle_deg);
  EXPECT_GE(p_median, 1.0);
  EXPECT_LE(p_median, 3.0);
  EXPECT_GE(a_median, 1.0);
  EXPECT_LE(a_median, 3.0);
  // Most seeds are in the band (the two errors are nearly independent, so "both" is rarer).
  int position_in_band = 0, angle_in_band = 0, both_in_band = 0;
  for (size_t i = 0; i < position_cm.size(); ++i) {
    const bool p = position_cm[i] >= 1 && position_cm[i] <= 3, a = angle_deg[i] >= 1 && angle_deg[i] <= 3;
    position_in_band += p;
    angle_in_band += a;
    both_in_band += p && a;
  }
  // Measured: 42 / 40 / 35 of 50.
  EXPECT_GE(position_in_band, 35) << "of 50 seeds";
  EXPECT_GE(angle_in_band, 33) << "of 50 seeds";
  EXPECT_GE(both_in_band, 28) << "of 50 seeds";
}

TEST(KinematicErrorTest, DeterministicPerSeed) {
  KinematicErrorParams params = DefaultKinematicError();
  params.seed = 42;
  const KinematicErrorValues a = ResolveKinematicError(Baxter(), params);
  const KinematicErrorValues b = ResolveKinematicError(Baxter(), params);
  EXPECT_EQ(a.joint_offsets, b.joint_offsets);
  EXPECT_EQ(a.link_length_changes, b.link_length_changes);
  EXPECT_EQ(a.joint_offsets.size(), 14u);
  params.seed = 43;
  EXPECT_NE(ResolveKinematicError(Baxter(), params).joint_offsets, a.joint_offsets);
  // Naming one joint leaves the others' draws alone.
  params.seed = 42;
  params.joint_offsets["left_e0"] = 0.01;
  const KinematicErrorValues c = ResolveKinematicError(Baxter(), params);
  EXPECT_EQ(c.joint_offsets.at("left_e0"), 0.01);
  EXPECT_EQ(c.joint_offsets.at("left_e1"), a.joint_offsets.at("left_e1"));
  EXPECT_EQ(c.link_length_changes, a.link_length_changes);
}

TEST(KinematicErrorTest, ZeroOffsetOnTheWristRotatesTheCameraAboutTheWristAxis) {
  KinematicErrorParams params;
  params.enabled = true;  // no drawn error: both standard deviations are 0
  const double offset = 2 * kDeg;
  params.joint_offsets["left_w2"] = offset;
  const KinematicChain nominal(Baxter(), "base", "left_hand_camera"), true_chain(ApplyKinematicError(Baxter(), params), "base", "left_hand_camera");
  for (const VectorX& q : TableTopConfigurations()) {
    VectorX q_shifted = q;
    q_shifted[6] += offset;
    const Pose X_true = true_chain.ForwardKinematics(q);
    EXPECT_TRUE(X_true.isApprox(nominal.ForwardKinematics(q_shifted), 1e-12));
    // The camera turned by the offset about w2's axis (through the w2 joint).
    const Pose X_nominal = nominal.ForwardKinematics(q);
    EXPECT_NEAR(OrientationError(X_nominal, X_true), offset, 1e-12);
    const Eigen::AngleAxisd turn(X_true.linear() * X_nominal.linear().transpose());
    const Vector3 w2_axis = nominal.JointFrames(q)[6].linear().col(2);
    EXPECT_GT(std::abs(turn.axis().dot(w2_axis)), 1 - 1e-9);
  }
}

TEST(KinematicErrorTest, LinkLengthChangeLengthensTheOriginAlongItself) {
  KinematicErrorParams params;
  params.link_length_changes["left_e1"] = 0.01;
  const RobotModel truth = ApplyKinematicError(Baxter(), params);
  const Joint& a = Baxter().joints()[Baxter().JointIndex("left_e1")];
  const Joint& b = truth.joints()[truth.JointIndex("left_e1")];
  EXPECT_NEAR(b.origin.translation().norm(), a.origin.translation().norm() + 0.01, 1e-15);
  EXPECT_TRUE(b.origin.translation().normalized().isApprox(a.origin.translation().normalized(), 1e-15));
  EXPECT_TRUE(b.origin.linear().isApprox(a.origin.linear(), 1e-15));
  // Only that joint changed.
  for (size_t j = 0; j < truth.joints().size(); ++j) {
    if (truth.joints()[j].name == "left_e1") continue;
    EXPECT_EQ(truth.joints()[j].origin.matrix(), Baxter().joints()[j].origin.matrix()) << truth.joints()[j].name;
  }
}

TEST(KinematicErrorTest, TrueRobotUrdfDescribesTheTrueRobot) {
  const RobotModel truth = ApplyKinematicError(Baxter(), DefaultKinematicError());
  const RobotModel reloaded = RobotModel::FromUrdfString(truth.urdf_xml(), "true robot");
  const KinematicChain a(truth, "base", "left_hand_camera"), b(reloaded, "base", "left_hand_camera");
  for (const VectorX& q : TableTopConfigurations())
    EXPECT_TRUE(a.ForwardKinematics(q).isApprox(b.ForwardKinematics(q), 1e-12));
}

TEST(KinematicErrorTest, UnknownOrFixedJointNamesThrow) {
  KinematicErrorParams params;
  params.joint_offsets["left_elbow"] = 0.01;
  EXPECT_NE(ThrownMessage([&] { ApplyKinematicError(Baxter(), params); }).find("'left_elbow'"), std::string::npos);
  params.joint_offsets.clear();
  params.link_length_changes["head_pan"] = 0.01;
  EXPECT_NE(ThrownMessage([&] { ApplyKinematicError(Baxter(), params); }).find("'head_pan'"), std::string::npos);
}

TEST(KinematicErrorTest, ParsesDegreesAndMillimetres) {
  const YAML::Node node = YAML::Load(
      "{enabled: true, seed: 7, joint_offset_std_deg: 0.25, link_length_std_mm: 2,"
      " joint_offsets_deg: {left_w2: 1.5}, link_length_changes_mm: {left_e1: -3}}");
  const KinematicErrorParams p = ParseKinematicError(node, "scene.yaml: robot.kinematic_error");
  EXPECT_TRUE(p.enabled);
  EXPECT_EQ(p.seed, 7u);
  EXPECT_NEAR(p.joint_offset_std, 0.25 * kDeg, 1e-15);
  EXPECT_NEAR(p.link_length_std, 0.002, 1e-15);
  EXPECT_NEAR(p.joint_offsets.at("left_w2"), 1.5 * kDeg, 1e-15);
  EXPECT_NEAR(p.link_length_changes.at("left_e1"), -0.003, 1e-15);

  // Missing fields keep the defaults.
  const KinematicErrorParams d = DefaultKinematicError();
  const KinematicErrorParams partial = ParseKinematicError(YAML::Load("{seed: 3}"), "ctx");
  EXPECT_EQ(partial.seed, 3u);
  EXPECT_EQ(partial.enabled, d.enabled);
  EXPECT_EQ(partial.joint_offset_std, d.joint_offset_std);
  EXPECT_EQ(partial.link_length_std, d.link_length_std);
  EXPECT_EQ(ParseKinematicError(YAML::Node(), "ctx").seed, d.seed);

  // The JSON record uses the same fields and units.
  const nlohmann::json j = ToJson(p);
  EXPECT_NEAR(j["joint_offsets_deg"]["left_w2"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(j["link_length_std_mm"].get<double>(), 2, 1e-12);
}

TEST(KinematicErrorTest, BadYamlNamesTheField) {
  const auto message = [](const std::string& yaml) {
    return ThrownMessage([&] { ParseKinematicError(YAML::Load(yaml), "scene.yaml"); });
  };
  EXPECT_NE(message("{joint_offset_std_deg: abc}").find("joint_offset_std_deg"), std::string::npos);
  EXPECT_NE(message("{joint_offset_std_deg: -1}").find("joint_offset_std_deg"), std::string::npos);
  EXPECT_NE(message("{joint_offsets_deg: {left_w2: x}}").find("joint_offsets_deg.left_w2"), std::string::npos);
  EXPECT_NE(message("{joint_offsets_deg: [1, 2]}").find("joint_offsets_deg"), std::string::npos);
  EXPECT_NE(message("{link_lenght_std_mm: 2}").find("unknown field 'link_lenght_std_mm'"), std::string::npos);
  EXPECT_NE(message("{enabled: perhaps}").find("scene.yaml"), std::string::npos);
}

}  // namespace
}  // namespace vsrrt
