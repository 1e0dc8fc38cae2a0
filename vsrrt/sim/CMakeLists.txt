# vsrrt_sim: the MuJoCo world of a scene (robot, table, objects, cameras), headless rendering, ground truth.
# MuJoCo and OpenCV stay private. EGL and OSMesa are NOT linked: gl_context.cc opens them at run time
# (dlopen), so a machine without them gets a clear vsrrt::Error naming the packages instead of a program
# that cannot start, and only one GL library is ever loaded (MuJoCo binds to the first one it finds).
find_package(mujoco REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d)
find_path(VSRRT_EGL_INCLUDE_DIR EGL/egl.h)
find_path(VSRRT_OSMESA_INCLUDE_DIR GL/osmesa.h)
if(NOT VSRRT_EGL_INCLUDE_DIR OR NOT VSRRT_OSMESA_INCLUDE_DIR)
  message(FATAL_ERROR "vsrrt_sim needs the EGL and OSMesa headers: apt-get install libegl-dev libosmesa6-dev")
endif()

set(VSRRT_SIM_SOURCES
  collision_monitor.cc
  depth_noise.cc
  gl_context.cc
  mjcf_builder.cc
  simulator.cc
  texture.cc
  virtual_camera.cc
)
# The scene file loader and the random scene generator (written with the scene format).
foreach(src scene.cc scene_generator.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    list(APPEND VSRRT_SIM_SOURCES ${src})
  endif()
endforeach()

add_library(vsrrt_sim ${VSRRT_SIM_SOURCES})
target_include_directories(vsrrt_sim PRIVATE ${VSRRT_EGL_INCLUDE_DIR} ${VSRRT_OSMESA_INCLUDE_DIR})
target_link_libraries(vsrrt_sim
  PUBLIC vsrrt_robot vsrrt_common
  PRIVATE mujoco::mujoco opencv_core opencv_imgproc ${CMAKE_DL_LIBS})
set_target_properties(vsrrt_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Unit tests that need no OpenGL, and the simulator tests (render with EGL or OSMesa).
vsrrt_add_test(sim_test
  SOURCES test/texture_test.cc test/virtual_camera_test.cc test/collision_monitor_test.cc test/mjcf_builder_test.cc
          test/depth_noise_test.cc test/gl_context_test.cc test/simulator_test.cc test/mesh_robot_test.cc
  LIBS vsrrt_sim opencv_core opencv_imgproc opencv_features2d)

# Tests of the scene loader and generator.
set(VSRRT_SCENE_TESTS "")
foreach(src test/scene_test.cc test/scene_generator_test.cc)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${src})
    list(APPEND VSRRT_SCENE_TESTS ${src})
  endif()
endforeach()
if(VSRRT_SCENE_TESTS)
  vsrrt_add_test(scene_test SOURCES ${VSRRT_SCENE_TESTS} LIBS vsrrt_sim)
endif()
