# planning_bench's OMPL benchmark log (issue 12), run on three tabletop reach problems: the OMPL version
# from OMPL's headers (it must agree with the version of OMPL's CMake package), the first run's seed in the
# header and each run's own seed as a run property, the process's peak memory (not a made-up limit).
# Run by ctest: cmake -DBENCH=planning_bench -DOUT=DIR -DOMPL_VERSION=X.Y.Z -P planning_bench_log_test.cmake
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${BENCH}" --reach --seeds=3 --planners=RRTConnect "--out=${OUT}"
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "planning_bench exited ${rc}: ${err}")
endif()
set(log "${OUT}/tabletop_reach.log")
if(NOT EXISTS "${log}")
  message(FATAL_ERROR "planning_bench wrote no ${log}")
endif()
file(STRINGS "${log}" lines)
list(GET lines 0 first)
if(NOT first STREQUAL "OMPL version ${OMPL_VERSION}")
  message(FATAL_ERROR "${log}: first line '${first}', expected 'OMPL version ${OMPL_VERSION}'")
endif()
set(header_seed "")
set(memory "")
set(run_seeds "")
foreach(line IN LISTS lines)
  if(line MATCHES "^([0-9]+) is the random seed$")
    set(header_seed "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^([0-9]+) MB per run$")
    set(memory "${CMAKE_MATCH_1}")
  elseif(line MATCHES "; ([0-9]+); $")  # a run: its last property is its seed
    list(APPEND run_seeds "${CMAKE_MATCH_1}")
  endif()
endforeach()
if(NOT header_seed STREQUAL "0")
  message(FATAL_ERROR "${log}: header seed '${header_seed}', expected the first run's seed 0")
endif()
# Two planners (the sphere checker's and the FCL baseline's), seeds 0, 1, 2 each.
if(NOT run_seeds STREQUAL "0;1;2;0;1;2")
  message(FATAL_ERROR "${log}: run seeds '${run_seeds}', expected 0;1;2;0;1;2")
endif()
# The peak resident set of a process that loaded the Baxter and planned: tens of MB, not 0, not 8192.
if(memory STREQUAL "" OR memory LESS 10 OR memory GREATER 4000)
  message(FATAL_ERROR "${log}: '${memory} MB per run' is not a peak resident set")
endif()
message(STATUS "OMPL log: version ${OMPL_VERSION}, seeds ${run_seeds}, ${memory} MB")
