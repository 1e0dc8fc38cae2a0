#include "vsrrt/sim/mjcf_builder.h"

#include <gtest/gtest.h>

#include "vsrrt/common/error.h"

namespace vsrrt {
namespace {

// A two-link arm with a camera frame, enough to check the MJCF the builder writes.
const char* kUrdf = R"(<robot name="mini">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="arm">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.04" length="0.4"/></geometry></collision>
  </link>
  <link name="cam"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/><limit lower="-1.5" upper="2" effort="10" velocity="1"/></joint>
  <joint name="cam_fixed" type="fixed"><parent link="arm"/><child link="cam"/><origin xyz="0 0 0.4"/></joint>
</robot>)";

Scene MiniScene() {
  Scene scene;
  scene.wrist_camera.link = "cam";
  SceneObject o;
  o.name = "a<b>&\"c\"";
  o.shape = ObjectShape::kCylinder;
  o.size = {0.1, 0.1, 0.2};
  scene.objects.push_back(o);
  return scene;
}

TEST(MjcfBuilderTest, WritesBodiesJointsServosCamerasAndTextures) {
  const RobotModel robot = RobotModel::FromUrdfString(kUrdf, "mini.urdf");
  const MjcfModel model = BuildMjcf(MiniScene(), robot, SimOptions{}, 1920, 1440);
  const std::string& xml = model.xml;
  EXPECT_NE(xml.find("autolimits=\"true\""), std::string::npos);
  EXPECT_NE(xml.find("<body name=\"arm\""), std::string::npos);
  EXPECT_NE(xml.find("<joint name=\"shoulder\" type=\"hinge\" axis=\"0 1 0\" range=\"-1.5 2\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<position name=\"servo:shoulder\" joint=\"shoulder\""), std::string::npos);
  EXPECT_NE(xml.find("ctrlrange=\"-1.5 2\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"robot:arm:0\" type=\"cylinder\" size=\"0.040000000000000001 0.20000000000000001\""),
            std::string::npos) << xml;
  // Robot geoms collide only with the environment's.
  EXPECT_NE(xml.find("contype=\"1\" conaffinity=\"2\""), std::string::npos);
  EXPECT_NE(xml.find("contype=\"2\" conaffinity=\"1\""), std::string::npos);
  // Cameras: optical frame rotated by pi about x (quaternion w=0, x=1).
  EXPECT_NE(xml.find("<camera name=\"wrist\" pos=\"0 0 0\" quat=\"0 1 0 0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<camera name=\"depth\""), std::string::npos);
  EXPECT_NE(xml.find("offwidth=\"1920\" offheight=\"1440\""), std::string::npos);
  // Names are escaped.
  EXPECT_NE(xml.find("name=\"object:a&lt;b&gt;&amp;&quot;c&quot;\" type=\"cylinder\""), std::string::npos) << xml;
  // Table (2D, long side along columns), floor, one cube texture per object.
  ASSERT_EQ(model.textures.size(), 3u);
  EXPECT_EQ(model.textures[0].name, "tex_table");
  EXPECT_EQ(model.textures[0].width, 1024);  // the table's y extent (1.4 m) is its longer side
  EXPECT_EQ(model.textures[0].height, 585);
  EXPECT_TRUE(model.textures[2].cube);
}

TEST(MjcfBuilderTest, AFlatObjectHasNoTextureAndTheOccluderIsAMocapBodyThatTouchesNothing) {
  const RobotModel robot = RobotModel::FromUrdfString(kUrdf, "mini.urdf");
  Scene scene = MiniScene();
  EXPECT_EQ(BuildMjcf(scene, robot, SimOptions{}, 640, 480).xml.find("occluder"), std::string::npos) << "none by default";
  scene.objects[0].flat_colour = true;
  scene.occluder.enabled = true;
  scene.occluder.size = {0.2, 0.1, 0.005};
  const MjcfModel model = BuildMjcf(scene, robot, SimOptions{}, 640, 480);
  // Textures: the table's, the floor's and the occluder's; none for the flat object.
  ASSERT_EQ(model.textures.size(), 3u);
  EXPECT_EQ(model.textures[2].name, "tex_occluder");
  EXPECT_EQ(model.xml.find("tex_object_0"), std::string::npos);
  EXPECT_NE(model.xml.find("<material name=\"mat_object_0\" rgba="), std::string::npos) << model.xml;
  EXPECT_NE(model.xml.find("<body name=\"occluder\" mocap=\"true\" pos="), std::string::npos) << model.xml;
  EXPECT_NE(model.xml.find("<geom name=\"occluder\" type=\"box\" size=\"0.10000000000000001 0.050000000000000003 "
                           "0.0025000000000000001\" material=\"mat_occluder\" contype=\"0\" conaffinity=\"0\"/>"),
            std::string::npos) << model.xml;
  scene.occluder.size.z() = 0;
  EXPECT_THROW(BuildMjcf(scene, robot, SimOptions{}, 640, 480), Error);
}

TEST(MjcfBuilderTest, RejectsBadScenes) {
  const RobotModel robot = RobotModel::FromUrdfString(kUrdf, "mini.urdf");
  Scene scene = MiniScene();
  scene.wrist_camera.link = "left_hand_camera";
  try {
    BuildMjcf(scene, robot, SimOptions{}, 640, 480);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'left_hand_camera'"), std::string::npos) << e.what();
  }
  scene = MiniScene();
  scene.objects.push_back(scene.objects[0]);
  EXPECT_THROW(BuildMjcf(scene, robot, SimOptions{}, 640, 480), Error);
  scene = MiniScene();
  scene.objects[0].size.z() = 0;
  EXPECT_THROW(BuildMjcf(scene, robot, SimOptions{}, 640, 480), Error);
}


}  // namespace
}  // namespace vsrrt
