# vsrrt_servo: features and matching (OpenCV; SURF written here), the IBVS law (ViSP) and the controller
# that maps it to joint motion with the nominal robot model. ViSP stays private (no ViSP type in a header).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d)
find_package(VISP REQUIRED COMPONENTS visp_core visp_visual_features visp_vs)

add_library(vsrrt_servo
  integral_image.cc
  surf.cc
  features.cc
  hamming_knn.cc
  matcher.cc
  masked_feature_extractor.cc
  servo_params.cc
  servo_reference.cc
  ibvs_law.cc
  joint_motion.cc
  ibvs_controller.cc
)
target_include_directories(vsrrt_servo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsrrt_servo
  PUBLIC vsrrt_common vsrrt_robot opencv_core opencv_features2d opencv_flann opencv_calib3d opencv_imgproc
  PRIVATE visp_core visp_visual_features visp_vs)
set_target_properties(vsrrt_servo PROPERTIES POSITION_INDEPENDENT_CODE ON)
# ViSP's targets compile us with -fopenmp (Eigen's products then call the OpenMP runtime) and link
# gcc's libgomp; under clang (the fuzz build) the runtime is clang's libomp, which -fopenmp links.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_link_options(vsrrt_servo INTERFACE -fopenmp)
endif()

vsrrt_add_test(servo_test
  SOURCES test/integral_image_test.cc test/surf_test.cc test/features_test.cc test/matcher_test.cc test/hamming_knn_test.cc
  LIBS vsrrt_servo)

# The controller on plain data: parameters, reference I/O, the IBVS law against a hand-written one,
# the joint mapping, and closed loops on a kinematic camera model (no simulator).
vsrrt_add_test(servo_control_test
  SOURCES test/servo_params_test.cc test/servo_reference_test.cc test/ibvs_law_test.cc test/joint_motion_test.cc
          test/masked_feature_extractor_test.cc test/ibvs_controller_test.cc
  LIBS vsrrt_servo)
target_compile_definitions(servo_control_test PRIVATE
  VSRRT_BAXTER_URDF="${PROJECT_SOURCE_DIR}/models/baxter/baxter.urdf")
