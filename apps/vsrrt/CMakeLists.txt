find_package(CLI11 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)  # plan's path.png drawing
# Each subcommand is one <name>_command.cc that registers itself (see command.h).
file(GLOB VSRRT_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_command.cc)
# What the subcommands share beyond parsing (the robot and scene a command names, a scene's obstacles,
# ground truth, a mission's inputs and outputs): a library, so that the Python module (python/) answers
# as the program does by calling the same functions.
add_library(vsrrt_app_support STATIC scene_options.cc scene_obstacles.cc sim_outputs.cc mission_run.cc)
target_link_libraries(vsrrt_app_support PUBLIC vsrrt_common vsrrt_robot vsrrt_sim CLI11::CLI11)
foreach(stage perception planning servo pipeline)
  if(TARGET vsrrt_${stage})
    target_link_libraries(vsrrt_app_support PUBLIC vsrrt_${stage})
  endif()
endforeach()
set_target_properties(vsrrt_app_support PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(vsrrt main.cc ${VSRRT_COMMAND_SOURCES})
target_compile_definitions(vsrrt PRIVATE VSRRT_VERSION="${PROJECT_VERSION}")
target_link_libraries(vsrrt PRIVATE vsrrt_app_support opencv_core opencv_imgproc)

# vsrrt batch, end to end (two seeds in two worker processes, ~15-30 s), its program replaced on disk
# mid-batch, and its bad-input exits.
foreach(case end_to_end program_replaced bad_input)
  add_test(NAME vsrrt.BatchCommand.${case}
           COMMAND ${CMAKE_COMMAND} -DVSRRT=$<TARGET_FILE:vsrrt> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/batch_test_${case}
                   -DCASE=${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/batch_test.cmake)
  set_tests_properties(vsrrt.BatchCommand.${case} PROPERTIES TIMEOUT 180)
endforeach()

# vsrrt demo / run through the program: the demo end to end, a stage failure, bad input (see run_test.cmake).
foreach(case demo stage_failure bad_input)
  add_test(NAME vsrrt.RunCommand.${case}
           COMMAND ${CMAKE_COMMAND} -DVSRRT=$<TARGET_FILE:vsrrt> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/run_test_${case}
                   -DCONFIG_DIR=${CMAKE_CURRENT_BINARY_DIR}/run_test_${case}_config -DCASE=${case}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_test.cmake)
  set_tests_properties(vsrrt.RunCommand.${case} PROPERTIES TIMEOUT 180)
endforeach()

# Issue 11 through the program (see reliability_test.cmake): bad input over the limits exits 2 within a
# 200 MB data limit (none in a sanitized build: ASan reserves terabytes), and runs are deterministic.
if(VSRRT_SANITIZE)
  set(VSRRT_TEST_DATA_LIMIT_KB 0)
else()
  set(VSRRT_TEST_DATA_LIMIT_KB 204800)
endif()
foreach(case bad_input_limits determinism faults)
  add_test(NAME vsrrt.Reliability.${case}
           COMMAND ${CMAKE_COMMAND} -DVSRRT=$<TARGET_FILE:vsrrt> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reliability_test_${case}
                   -DCASE=${case} -DFINDINGS=${CMAKE_SOURCE_DIR}/fuzz/findings -DDATA_LIMIT_KB=${VSRRT_TEST_DATA_LIMIT_KB}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/reliability_test.cmake)
  set_tests_properties(vsrrt.Reliability.${case} PROPERTIES TIMEOUT 300)
endforeach()
set_tests_properties(vsrrt.Reliability.faults PROPERTIES TIMEOUT 600)  # 8 missions

# Robots from their files: MoveIt's Panda through --urdf/--srdf and through its robot config; bad robots.
foreach(case moveit_panda panda_stages bad_robot)
  add_test(NAME vsrrt.RobotCommand.${case}
           COMMAND ${CMAKE_COMMAND} -DVSRRT=$<TARGET_FILE:vsrrt> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/robot_test_${case}
                   -DCASE=${case} -DSHARED=${VSRRT_SHARED_DATA_DIR} -DPACKAGES=${CMAKE_BINARY_DIR}/ros_packages
                   -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/robot_test.cmake)
  set_tests_properties(vsrrt.RobotCommand.${case} PROPERTIES TIMEOUT 300)
endforeach()
