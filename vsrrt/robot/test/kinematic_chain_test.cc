#include "vsrrt/robot/kinematic_chain.h"

#include <algorithm>
#include <functional>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <urdf_parser/urdf_parser.h>

#include "vsrrt/common/error.h"
#include "vsrrt/common/file_io.h"
#include "vsrrt/robot/test/fixture.h"

namespace vsrrt {
namespace {

using test::Baxter;

// The oracle: a KDL chain built straight from urdfdom's model (independent of RobotModel), the way
// a URDF joint maps onto KDL: segment frame = origin, joint axis expressed in the parent frame.
KDL::Chain KdlChain(const urdf::ModelInterface& model, const std::string& base, const std::string& tip) {
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = model.getLink(tip); link && link->name != base; link = link->getParent()) {
    if (!link->parent_joint) throw std::runtime_error(tip + " is not below " + base);
    path.push_back(link->parent_joint);
  }
  std::reverse(path.begin(), path.end());
  KDL::Chain chain;
  for (const auto& joint : path) {
    const urdf::Pose& o = joint->parent_to_joint_origin_transform;
    double x, y, z, w;
    o.rotation.getQuaternion(x, y, z, w);
    const KDL::Frame F(KDL::Rotation::Quaternion(x, y, z, w), KDL::Vector(o.position.x, o.position.y, o.position.z));
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
      const KDL::Vector axis = F.M * KDL::Vector(joint->axis.x, joint->axis.y, joint->axis.z);
      chain.addSegment(KDL::Segment(joint->child_link_name, KDL::Joint(joint->name, F.p, axis, KDL::Joint::RotAxis), F));
    } else {
      chain.addSegment(KDL::Segment(joint->child_link_name, KDL::Joint(joint->name, KDL::Joint::Fixed), F));
    }
  }
  return chain;
}

urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("urdfdom rejected the test model");
  return model;
}

Pose ToPose(const KDL::Frame& F) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()[r] = F.p[r];
  }
  return X;
}

struct Deviation {
  double position = 0, rotation = 0, jacobian = 0;
};

// Largest differences between our chain and KDL's over `samples` random in-limit positions.
Deviation CompareWithKdl(const KinematicChain& ours, const KDL::Chain& kdl, int samples, std::uint64_t seed) {
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac(kdl);
  EXPECT_EQ(static_cast<int>(kdl.getNrOfJoints()), ours.num_joints());
  std::mt19937_64 rng(seed);
  Deviation d;
  KDL::JntArray q_kdl(ours.num_joints());
  KDL::Frame F;
  KDL::Jacobian J_kdl(ours.num_joints());
  Pose X;
  Matrix6X J;
  for (int s = 0; s < samples; ++s) {
    const VectorX q = ours.RandomPosition(rng);
    q_kdl.data = q;
    fk.JntToCart(q_kdl, F);
    jac.JntToJac(q_kdl, J_kdl);
    ours.ForwardKinematicsAndJacobian(q, &X, &J);
    const Pose X_kdl = ToPose(F);
    d.position = std::max(d.position, (X.translation() - X_kdl.translation()).norm());
    d.rotation = std::max(d.rotation, (X.linear() - X_kdl.linear()).cwiseAbs().maxCoeff());
    d.jacobian = std::max(d.jacobian, (J - J_kdl.data).cwiseAbs().maxCoeff());
  }
  return d;
}

std::string ThrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(KinematicChainTest, ForwardKinematicsAndJacobianMatchKdl) {
  const urdf::ModelInterfaceSharedPtr urdf_model = ParseWithUrdfdom(ReadTextFile(VSRRT_BAXTER_URDF));
  const std::pair<const char*, const char*> chains[] = {
      {"base", "left_hand_camera"}, {"base", "right_hand_camera"}, {"base", "left_gripper"}, {"left_arm_mount", "left_wrist"}};
  for (const auto& [base, tip] : chains) {
    SCOPED_TRACE(std::string(base) + " -> " + tip);
    const Deviation d = CompareWithKdl(KinematicChain(Baxter(), base, tip), KdlChain(*urdf_model, base, tip), 1000, 11);
    EXPECT_LT(d.position, 1e-9);
    EXPECT_LT(d.rotation, 1e-9);
    EXPECT_LT(d.jacobian, 1e-9);
  }
}

TEST(KinematicChainTest, OurUrdfHasTheReferenceKinematics) {
  const std::string path = test::ReferenceUrdfPath();
  if (path.empty()) GTEST_SKIP() << "reference URDF not found under " << VSRRT_SHARED_DATA_DIR << "/baxter";
  const urdf::ModelInterfaceSharedPtr reference = urdf::parseURDFFile(path);
  ASSERT_TRUE(reference);
  for (const char* tip : {"left_hand", "right_hand", "left_gripper", "right_gripper"}) {
    const Deviation d = CompareWithKdl(KinematicChain(Baxter(), "base", tip), KdlChain(*reference, "base", tip), 200, 5);
    EXPECT_LT(d.position, 1e-9) << tip;
    EXPECT_LT(d.rotation, 1e-9) << tip;
    EXPECT_LT(d.jacobian, 1e-9) << tip;
  }
}

// Axes other than z, a negative axis, a continuous joint and fixed joints between them.
TEST(KinematicChainTest, GeneralAxesMatchKdl) {
  const std::string xml = R"(<robot name="toy">
    <link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/><link name="f"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.1"/><axis xyz="1 0 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
    <joint name="fixed1" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0.4 0" rpy="1 0.5 0"/></joint>
    <joint name="j2" type="revolute"><parent link="c"/><child link="d"/>
      <origin xyz="0.2 0 0.1" rpy="0 0 0.7"/><axis xyz="0 -1 0"/><limit lower="-1" upper="3" effort="1" velocity="1"/></joint>
    <joint name="j3" type="continuous"><parent link="d"/><child link="e"/>
      <origin xyz="0 0 0.25" rpy="0 1.5707963267948966 0"/><axis xyz="0.6 0.8 0"/></joint>
    <joint name="tool" type="fixed"><parent link="e"/><child link="f"/><origin xyz="0.05 0.01 0.1" rpy="0.2 0.2 0.2"/></joint>
    </robot>)";
  const RobotModel model = RobotModel::FromUrdfString(xml, "toy");
  const KinematicChain chain(model, "a", "f");
  ASSERT_EQ(chain.num_joints(), 3);
  const Deviation d = CompareWithKdl(chain, KdlChain(*ParseWithUrdfdom(xml), "a", "f"), 1000, 2);
  EXPECT_LT(d.position, 1e-9);
  EXPECT_LT(d.rotation, 1e-9);
  EXPECT_LT(d.jacobian, 1e-9);
  // JointFrames are the URDF joint frames: they match the model's link poses.
  std::mt19937_64 rng(1);
  const VectorX q = chain.RandomPosition(rng);
  const std::vector<Pose> frames = chain.JointFrames(q);
  const std::vector<Pose> links = model.LinkPoses(q);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_TRUE(frames[0].isApprox(links[model.LinkIndex("b")], 1e-12));
  EXPECT_TRUE(frames[1].isApprox(links[model.LinkIndex("d")], 1e-12));
  EXPECT_TRUE(frames[2].isApprox(links[model.LinkIndex("e")], 1e-12));
  EXPECT_TRUE(frames[3].isApprox(links[model.LinkIndex("f")], 1e-12));
}

TEST(KinematicChainTest, JacobianMatchesFiniteDifferences) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  std::mt19937_64 rng(7);
  const double h = 1e-6;
  for (int s = 0; s < 50; ++s) {
    const VectorX q = chain.RandomPosition(rng);
    const Matrix6X J = chain.Jacobian(q);
    const Pose X = chain.ForwardKinematics(q);
    for (int i = 0; i < chain.num_joints(); ++i) {
      VectorX qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Pose Xp = chain.ForwardKinematics(qp), Xm = chain.ForwardKinematics(qm);
      const Vector3 v = (Xp.translation() - Xm.translation()) / (2 * h);
      // Angular velocity from (R(q+h) - R(q-h)) / 2h = [w]x R.
      const Eigen::Matrix3d W = (Xp.linear() - Xm.linear()) / (2 * h) * X.linear().transpose();
      const Vector3 w(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-8) << "joint " << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-8) << "joint " << i;
    }
  }
}

TEST(KinematicChainTest, LeftArmHasTheArmJointsAndLimits) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  EXPECT_EQ(chain.base_link(), "base");
  EXPECT_EQ(chain.tip_link(), "left_hand_camera");
  const std::vector<std::string> names = {"left_s0", "left_s1", "left_e0", "left_e1", "left_w0", "left_w1", "left_w2"};
  EXPECT_EQ(chain.joint_names(), names);
  EXPECT_EQ(chain.lower()[3], -0.05);
  EXPECT_EQ(chain.upper()[3], 2.618);
  EXPECT_EQ(chain.velocity()[6], 4.0);
  const std::vector<int> movable = {0, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(chain.movable_indices(), movable);
  const KinematicChain right(Baxter(), "base", "right_hand_camera");
  EXPECT_EQ(right.movable_indices()[0], 7);
  VectorX q_model = VectorX::LinSpaced(14, 0, 13);
  EXPECT_EQ(right.FromModelPositions(q_model), VectorX::LinSpaced(7, 7, 13));
  EXPECT_TRUE(chain.WithinLimits(chain.MidPosition()));
  EXPECT_FALSE(chain.WithinLimits(VectorX::Zero(6)));
  EXPECT_TRUE(chain.WithinLimits(chain.Clamp(VectorX::Constant(7, 10))));
  // The tip frame is where the model puts it, and the last joint frame is the w2 link frame.
  const VectorX q = test::LeftReady();
  VectorX q_full = VectorX::Zero(14);
  q_full.head(7) = q;
  const std::vector<Pose> links = Baxter().LinkPoses(q_full);
  EXPECT_TRUE(chain.ForwardKinematics(q).isApprox(links[Baxter().LinkIndex("left_hand_camera")], 1e-12));
  EXPECT_TRUE(chain.JointFrames(q)[6].isApprox(links[Baxter().LinkIndex("left_wrist")], 1e-12));
}

TEST(KinematicChainTest, FixedSizeOverloadEqualsTheDynamicOne) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  std::mt19937_64 rng(9);
  const VectorX q = chain.RandomPosition(rng);
  Pose X1, X2;
  Matrix6X J1;
  Eigen::Matrix<double, 6, 7> J2;
  const Eigen::Matrix<double, 7, 1> q_fixed = q;
  chain.ForwardKinematicsAndJacobian(q, &X1, &J1);
  chain.ForwardKinematicsAndJacobian(q_fixed, &X2, J2);
  EXPECT_EQ(X1.matrix(), X2.matrix());
  EXPECT_EQ(J1, J2);
  EXPECT_EQ(J1, chain.Jacobian(q));
  EXPECT_EQ(X1.matrix(), chain.ForwardKinematics(q).matrix());
  chain.ForwardKinematicsAndJacobian(q, &X2, nullptr);
  EXPECT_EQ(X1.matrix(), X2.matrix());
}

TEST(KinematicChainTest, MisuseThrowsWithTheValues) {
  const KinematicChain chain(Baxter(), "base", "left_hand_camera");
  VectorX q = test::LeftReady();
  q[3] = 3.1;
  EXPECT_EQ(ThrownMessage([&] { chain.CheckPosition(q); }), "joint 'left_e1' = 3.1 rad is outside [-0.05, 2.618]");
  q[3] = std::nan("");
  EXPECT_NE(ThrownMessage([&] { chain.CheckPosition(q); }).find("'left_e1' = nan"), std::string::npos);
  EXPECT_NE(ThrownMessage([&] { chain.ForwardKinematics(VectorX::Zero(3)); }).find("needs 7 joint values, got 3"),
            std::string::npos);
  EXPECT_NE(ThrownMessage([] { KinematicChain(Baxter(), "base", "no_such_link"); }).find("'no_such_link'"),
            std::string::npos);
  EXPECT_NE(ThrownMessage([] { KinematicChain(Baxter(), "left_hand", "right_hand"); }).find("not below"),
            std::string::npos);
}

}  // namespace
}  // namespace vsrrt
