# vsrrt_robot: the robot description (URDF through urdfdom, meshes through assimp, convex hulls through
# qhull, SRDF through tinyxml2), FK / Jacobian / IK of serial chains, and the kinematic error model.
# urdfdom, assimp, qhull and tinyxml2 stay private; KDL is only a test oracle.
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED)
find_package(tinyxml2 REQUIRED)

add_library(vsrrt_robot
  robot_model.cc
  resource_uri.cc
  triangle_mesh.cc
  collada_limits.cc
  srdf.cc
  robot_description.cc
  kinematic_chain.cc
  inverse_kinematics.cc
  kinematic_error.cc
)
target_link_libraries(vsrrt_robot
  PUBLIC vsrrt_common
  PRIVATE urdfdom::urdfdom_model assimp::assimp Qhull::qhull_r tinyxml2::tinyxml2)
set_target_properties(vsrrt_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(robot_test
  SOURCES test/robot_model_test.cc test/kinematic_chain_test.cc test/inverse_kinematics_test.cc
          test/kinematic_error_test.cc test/resource_uri_test.cc test/triangle_mesh_test.cc test/srdf_test.cc
          test/collada_limits_test.cc
          test/robot_description_test.cc
  LIBS vsrrt_robot urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
target_include_directories(robot_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(robot_test PRIVATE
  VSRRT_BAXTER_URDF="${PROJECT_SOURCE_DIR}/models/baxter/baxter.urdf")
