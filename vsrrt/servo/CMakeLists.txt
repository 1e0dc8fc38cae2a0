# vsrrt_servo: features and matching (OpenCV; SURF written here), later the IBVS law (ViSP).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d)

add_library(vsrrt_servo
  integral_image.cc
  surf.cc
  features.cc
  matcher.cc
)
target_include_directories(vsrrt_servo PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsrrt_servo
  PUBLIC vsrrt_common opencv_core opencv_features2d opencv_flann opencv_calib3d opencv_imgproc)
set_target_properties(vsrrt_servo PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(servo_test
  SOURCES test/integral_image_test.cc test/surf_test.cc test/features_test.cc test/matcher_test.cc
  LIBS vsrrt_servo)
