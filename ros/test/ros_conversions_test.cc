// The conversions give back what they were given (clouds organized with their NaNs and colours, images,
// camera infos, poses) and name the field when a message is unusable.
#include "ros/ros_conversions.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt::ros1 {
namespace {

std_msgs::Header Stamp() {
  std_msgs::Header h;
  h.stamp = ros::Time(12, 500);
  h.frame_id = "camera_rgb_optical_frame";
  return h;
}

void ExpectThrowNaming(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error, expected one naming '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(RosConversions, OrganizedCloudRoundTripKeepsNansAndColours) {
  PointCloud cloud;
  cloud.width = 3;
  cloud.height = 2;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.points = {{0.1f, 0.2f, 1.0f}, {nan, nan, nan}, {-0.3f, 0.0f, 2.5f},
                  {0, 0, 0.5f},       {1, 2, 3},       {nan, nan, nan}};
  cloud.rgb = {{255, 0, 0}, {0, 0, 0}, {0, 255, 0}, {0, 0, 255}, {1, 2, 3}, {9, 9, 9}};
  const sensor_msgs::PointCloud2 msg = ToPointCloud2(cloud, Stamp());
  EXPECT_EQ(msg.width, 3u);
  EXPECT_EQ(msg.height, 2u);
  EXPECT_EQ(msg.header.frame_id, "camera_rgb_optical_frame");
  const PointCloud back = FromPointCloud2(msg, "cloud");
  ASSERT_TRUE(back.organized());
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (IsFinitePoint(cloud.points[i])) {
      EXPECT_EQ(back.points[i], cloud.points[i]) << i;
      EXPECT_EQ(back.rgb[i], cloud.rgb[i]) << i;
    } else {
      EXPECT_FALSE(IsFinitePoint(back.points[i])) << i;
    }
  }
}

TEST(RosConversions, CloudWithoutZOrTooShortIsNamed) {
  PointCloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.points = {{0, 0, 1}, {0, 0, 2}};
  sensor_msgs::PointCloud2 msg = ToPointCloud2(cloud, Stamp());
  sensor_msgs::PointCloud2 short_data = msg;
  short_data.data.resize(msg.point_step);
  ExpectThrowNaming([&] { FromPointCloud2(short_data, "/camera/depth_registered/points"); },
                    "/camera/depth_registered/points");
  msg.fields.erase(msg.fields.begin() + 2);  // z
  ExpectThrowNaming([&] { FromPointCloud2(msg, "cloud"); }, "z");
}

TEST(RosConversions, ImagesCameraInfoAndPosesRoundTrip) {
  ImageU8 rgb(4, 3, 3);
  for (std::size_t i = 0; i < rgb.data.size(); ++i) rgb.data[i] = std::uint8_t(i * 7);
  const sensor_msgs::Image msg = ToImageMsg(rgb, Stamp());
  EXPECT_EQ(msg.encoding, "rgb8");
  EXPECT_EQ(RgbFromImageMsg(msg, "image").data, rgb.data);

  CameraIntrinsics K;
  K.width = 320;
  K.height = 240;
  K.fx = 300;
  K.fy = 301;
  K.cx = 160.5;
  K.cy = 119;
  K.k1 = -0.1;
  const CameraIntrinsics back = FromCameraInfo(ToCameraInfo(K, Stamp()), "info");
  EXPECT_EQ(back.width, 320);
  EXPECT_EQ(back.height, 240);
  EXPECT_DOUBLE_EQ(back.fx, 300);
  EXPECT_DOUBLE_EQ(back.fy, 301);
  EXPECT_DOUBLE_EQ(back.cx, 160.5);
  EXPECT_DOUBLE_EQ(back.cy, 119);
  EXPECT_DOUBLE_EQ(back.k1, -0.1);
  sensor_msgs::CameraInfo zero = ToCameraInfo(K, Stamp());
  zero.width = 0;
  ExpectThrowNaming([&] { FromCameraInfo(zero, "/cameras/left_hand_camera/camera_info"); }, "left_hand_camera");

  Pose X = Pose::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vector3(0.1, -0.2, 1.3);
  EXPECT_TRUE(FromPoseMsg(ToPoseMsg(X), "pose").isApprox(X, 1e-12));
  EXPECT_TRUE(FromTransformMsg(ToTransformMsg(X), "tf").isApprox(X, 1e-12));
}

TEST(RosConversions, JointStateNamesTheMissingJoint) {
  sensor_msgs::JointState js;
  js.name = {"b", "a"};
  js.position = {2.0, 1.0};
  const VectorX q = JointPositionsFromState(js, {"a", "b"}, "/robot/joint_states");
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(q[1], 2.0);
  ExpectThrowNaming([&] { JointPositionsFromState(js, {"a", "c"}, "/robot/joint_states"); }, "'c'");
}

}  // namespace
}  // namespace vsrrt::ros1
