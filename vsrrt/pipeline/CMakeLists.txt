# vsrrt_pipeline: the stages put together on the simulator: the whole mission (mission.h), its parts on
# their own (perception and servo runs scored against ground truth), run records, the report, batches.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)

add_library(vsrrt_pipeline
  faults.cc
  robot_pixels.cc
  servo_simulation.cc
  servo_figures.cc
)
target_include_directories(vsrrt_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vsrrt_pipeline
  PUBLIC vsrrt_sim vsrrt_servo vsrrt_robot vsrrt_common
  PRIVATE opencv_core opencv_imgproc)
set_target_properties(vsrrt_pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Closed loops in the MuJoCo simulation (render with EGL or OSMesa): a few minutes on 2 cores at most.
vsrrt_add_test(pipeline_test
  SOURCES test/robot_pixels_test.cc test/servo_simulation_test.cc test/servo_figures_test.cc
  LIBS vsrrt_pipeline)

# Perception in simulation: render the pedestal camera, segment (nominal self-filter), score vs. truth.
target_sources(vsrrt_pipeline PRIVATE perception_simulation.cc)
target_link_libraries(vsrrt_pipeline PUBLIC vsrrt_perception)
vsrrt_add_test(pipeline_perception_test SOURCES test/perception_simulation_test.cc LIBS vsrrt_pipeline)

# The whole mission: calibration -> perception -> planning (OMPL) -> open-loop execution -> servo -> scoring.
target_sources(vsrrt_pipeline PRIVATE mission.cc frame_average.cc path_drawing.cc obstacle_depth.cc robot_config.cc simulated_robot.cc)
target_link_libraries(vsrrt_pipeline PUBLIC vsrrt_planning)

# Batch summary (vsrrt batch): run.json records -> success counts, failures by stage, percentiles, targets.
target_sources(vsrrt_pipeline PRIVATE batch_summary.cc)
vsrrt_add_test(pipeline_batch_test SOURCES test/batch_summary_test.cc test/faults_test.cc LIBS vsrrt_pipeline)

# The run report (report.html): one self-contained page; its test renders it in Debian's headless Chromium.
target_sources(vsrrt_pipeline PRIVATE report.cc)
target_link_libraries(vsrrt_pipeline PRIVATE opencv_imgcodecs)
vsrrt_add_test(pipeline_report_test SOURCES test/report_test.cc LIBS vsrrt_pipeline)

# The mission end to end in simulation (a few runs of a few seconds each).
vsrrt_add_test(pipeline_mission_test SOURCES test/mission_test.cc test/robot_config_test.cc test/simulated_robot_test.cc
  test/occlusion_test.cc
  LIBS vsrrt_pipeline)

# Pedestal depth frames averaged per pixel (the noise of n frames falls as 1 / sqrt(n)).
vsrrt_add_test(pipeline_frame_average_test SOURCES test/frame_average_test.cc LIBS vsrrt_pipeline)

# The reference view's depth from perception's boxes (the servo's Z* without the simulator's truth).
vsrrt_add_test(pipeline_obstacle_depth_test SOURCES test/obstacle_depth_test.cc LIBS vsrrt_pipeline)
