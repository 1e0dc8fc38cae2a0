# vsrrt_planning: planning scene, sphere collision checker, OMPL planners, time parameterization,
# MoveIt problem files. OMPL and FCL stay inside this library (no OMPL/FCL type in a public header).
find_package(ompl REQUIRED)
find_package(fcl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)

add_library(vsrrt_planning
  triangle_bvh.cc
  collision_object.cc
  mesh_sphere_cover.cc
  robot_collision_model.cc
  planning_scene.cc
  group_collision_checker.cc
  batch_collision_checker.cc
  internal/batch_kernel.cc
  internal/nearest_kernel.cc
  internal/pair_table.cc
  fcl_collision_checker.cc
  planning_group.cc
  motion_planner.cc
  trajectory.cc
  moveit_io.cc
  moveit_problem.cc
  internal/balanced_rrt_connect.cc
  internal/fast_rrt_connect.cc
)
target_include_directories(vsrrt_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(vsrrt_planning
  PUBLIC vsrrt_common vsrrt_robot
  PRIVATE ${OMPL_LIBRARIES} fcl PkgConfig::HWY)
# The kernels are compiled for every SIMD target Highway attains (scalar included) and must give each
# configuration the same answer on all of them: no contraction of a * b + c into fused multiply-adds.
set_source_files_properties(internal/batch_kernel.cc internal/nearest_kernel.cc PROPERTIES
  COMPILE_DEFINITIONS HWY_COMPILE_ALL_ATTAINABLE COMPILE_OPTIONS "-ffp-contract=off")
set_target_properties(vsrrt_planning PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(planning_test
  SOURCES
    test/collision_object_test.cc
    test/mesh_sphere_cover_test.cc
    test/mesh_collision_test.cc
    test/robot_collision_model_test.cc
    test/planning_scene_test.cc
    test/group_collision_checker_test.cc
    test/batch_collision_checker_test.cc
    test/nearest_kernel_test.cc
    test/pair_table_test.cc
    test/fcl_collision_checker_test.cc
    test/planning_group_test.cc
    test/motion_planner_test.cc
    test/trajectory_test.cc
    test/moveit_io_test.cc
  LIBS vsrrt_planning)
target_compile_definitions(planning_test PRIVATE VSRRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
