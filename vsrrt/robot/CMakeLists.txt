# vsrrt_robot: the robot model from URDF (urdfdom), FK / Jacobian / IK of serial chains, and the
# kinematic error model. urdfdom stays private; KDL is only a test oracle.
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)

add_library(vsrrt_robot
  robot_model.cc
  kinematic_chain.cc
  inverse_kinematics.cc
  kinematic_error.cc
)
target_link_libraries(vsrrt_robot
  PUBLIC vsrrt_common
  PRIVATE urdfdom::urdfdom_model)
set_target_properties(vsrrt_robot PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(robot_test
  SOURCES test/robot_model_test.cc test/kinematic_chain_test.cc test/inverse_kinematics_test.cc
          test/kinematic_error_test.cc
  LIBS vsrrt_robot urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
target_include_directories(robot_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(robot_test PRIVATE
  VSRRT_BAXTER_URDF="${PROJECT_SOURCE_DIR}/models/baxter/baxter.urdf")
