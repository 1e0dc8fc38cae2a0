# Google Benchmark programs: one per stage, each <stage>_bench.cc. Figures go to docs/BENCHMARKS.md.
foreach(stage robot sim perception planning servo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}_bench.cc AND TARGET vsrrt_${stage})
    add_executable(${stage}_bench ${stage}_bench.cc)
    target_link_libraries(${stage}_bench PRIVATE vsrrt_${stage} $<$<STREQUAL:${stage},perception>:vsrrt_sim> benchmark::benchmark)
  endif()
endforeach()

# planning_bench writes OMPL's benchmark log with the version from OMPL's headers.
if(TARGET planning_bench)
  find_package(ompl REQUIRED)
  target_include_directories(planning_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
  add_test(NAME bench.PlanningBench.ompl_log
           COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:planning_bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/ompl_log_test
                   -DOMPL_VERSION=${OMPL_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/planning_bench_log_test.cmake)
  set_tests_properties(bench.PlanningBench.ompl_log PROPERTIES TIMEOUT 120)
endif()

# servo_experiments: the paper's servo experiments (Figs. 8-10) and its future work, in simulation; data and
# figures for docs/EXPERIMENTS.md (scripts/experiments/*.sh run it). Not a Google Benchmark program.
if(TARGET vsrrt_pipeline)
  add_executable(servo_experiments servo_experiments.cc)
  target_link_libraries(servo_experiments PRIVATE vsrrt_pipeline)
endif()
