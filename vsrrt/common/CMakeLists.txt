# OpenCV stays private: image I/O (imgcodecs) and camera undistortion (calib3d); no OpenCV type in a header.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)

add_library(vsrrt_common
  camera.cc
  geometry.cc
  file_io.cc
  image.cc
  image_header.cc
  seed_list.cc
  statistics.cc
)
target_include_directories(vsrrt_common PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(vsrrt_common PRIVATE VSRRT_DATA_DIR="${VSRRT_DATA_DIR}")
target_link_libraries(vsrrt_common
  PUBLIC Eigen3::Eigen fmt::fmt spdlog::spdlog yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
set_target_properties(vsrrt_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(common_test
  SOURCES test/camera_test.cc test/geometry_test.cc test/file_io_test.cc test/image_test.cc test/image_header_test.cc
          test/seed_list_test.cc test/statistics_test.cc
  LIBS vsrrt_common opencv_imgcodecs)

# SVG line charts (svg_plot.h): for the run report and the docs figures.
target_sources(vsrrt_common PRIVATE xml_escape.cc svg_plot.cc)
vsrrt_add_test(common_svg_plot_test SOURCES test/svg_plot_test.cc LIBS vsrrt_common)
