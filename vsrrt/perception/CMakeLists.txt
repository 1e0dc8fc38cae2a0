# vsrrt_perception: depth image / PCD -> table plane, self-filter, clusters -> box obstacles.
# PCL stays inside this folder: only pcd_io.cc, pcl_reference.cc, pcl_organized_pipeline.cc and
# camera_self_calibration.cc include it
# (they compile slowly).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK TRUE)
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters features sample_consensus segmentation registration)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(octomap REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)

add_library(vsrrt_perception
  point_cloud.cc
  pcd_io.cc
  segmentation_params.cc
  obstacle.cc
  obstacle_shapes.cc
  camera_self_calibration.cc
  oriented_box.cc
  box_fitting.cc
  plane_fit.cc
  self_filter.cc
  organized_clustering.cc
  pcl_reference.cc
  pcl_organized_pipeline.cc
  internal/back_projection_kernel.cc
  internal/plane_projection_kernel.cc
  segmenter.cc
  segmentation_metrics.cc
  segmentation_drawing.cc
  synthetic_scene.cc
)
target_include_directories(vsrrt_perception PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(vsrrt_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(vsrrt_perception PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(vsrrt_perception
  PUBLIC vsrrt_common
  PRIVATE ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES} opencv_core opencv_imgproc PkgConfig::HWY)
# The kernels are compiled for every SIMD target Highway attains (scalar included) and give the same bits on
# each: no contraction of a * b + c into fused multiply-adds.
set_source_files_properties(internal/back_projection_kernel.cc internal/plane_projection_kernel.cc PROPERTIES
  COMPILE_DEFINITIONS HWY_COMPILE_ALL_ATTAINABLE COMPILE_OPTIONS "-ffp-contract=off"
  SKIP_UNITY_BUILD_INCLUSION ON)
if(TARGET vsrrt_robot)
  target_link_libraries(vsrrt_perception PUBLIC vsrrt_robot)
endif()
set_target_properties(vsrrt_perception PROPERTIES POSITION_INDEPENDENT_CODE ON)

vsrrt_add_test(perception_test
  SOURCES
    test/point_cloud_test.cc
    test/pcd_io_test.cc
    test/segmentation_params_test.cc
    test/oriented_box_test.cc
    test/box_fitting_test.cc
    test/plane_fit_test.cc
    test/self_filter_test.cc
    test/organized_clustering_test.cc
    test/back_projection_kernel_test.cc
    test/plane_projection_kernel_test.cc
    test/segmenter_test.cc
    test/obstacle_shapes_test.cc
    test/camera_self_calibration_test.cc
    test/segmentation_metrics_test.cc
    test/segmentation_drawing_test.cc
    test/real_data_test.cc
    test/pcl_reference_test.cc
    test/pcl_organized_pipeline_test.cc
  LIBS vsrrt_perception)
