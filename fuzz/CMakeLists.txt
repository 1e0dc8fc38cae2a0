# Fuzz harnesses, one per reader of outside input (docs/RELIABILITY.md). Each <name>_fuzzer.cc defines
# LLVMFuzzerTestOneInput and is built twice:
#   fuzz_<name>_replay  always, with the project's compiler and replay_main.cc: ctest `fuzz.<name>.replay`
#                       runs it on fuzz/corpus/<name>, fuzz/findings/<name> and its seed files (below);
#   fuzz_<name>         with -DVSRRT_FUZZ=ON and clang (`make fuzz`): the libFuzzer program.
# `make fuzz` reads the list of harnesses, their dictionaries and seeds from ${CMAKE_BINARY_DIR}/fuzz/harnesses.txt.

add_library(vsrrt_fuzz_input STATIC fuzz_input.cc)
target_include_directories(vsrrt_fuzz_input PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(vsrrt_fuzz_input PUBLIC vsrrt_common)

set(VSRRT_FUZZ_LIST "${CMAKE_CURRENT_BINARY_DIR}/harnesses.txt")
file(WRITE "${VSRRT_FUZZ_LIST}" "")
add_custom_target(vsrrt_fuzzers)

# vsrrt_fuzz_harness(NAME LIBS lib... [SEEDS path...] [SHARED_SEEDS path...]): the harness <NAME>_fuzzer.cc
# linked with LIBS; besides corpus/<NAME>, its seeds are SEEDS (files of this repository, e.g. the models
# and scenes) and SHARED_SEEDS (files under ../shared/data = VSRRT_SHARED_DATA_DIR, replayed when present).
function(vsrrt_fuzz_harness name)
  cmake_parse_arguments(H "" "" "LIBS;SEEDS;SHARED_SEEDS" ${ARGN})
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cc)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} --optional ${CMAKE_CURRENT_SOURCE_DIR}/findings/${name})
  set(seed_files "")
  foreach(seed ${H_SEEDS})
    list(APPEND inputs ${CMAKE_SOURCE_DIR}/${seed})
    list(APPEND seed_files ${CMAKE_SOURCE_DIR}/${seed})
  endforeach()
  foreach(seed ${H_SHARED_SEEDS})
    list(APPEND inputs --optional ${VSRRT_SHARED_DATA_DIR}/${seed})
    list(APPEND seed_files ${VSRRT_SHARED_DATA_DIR}/${seed})
  endforeach()

  add_executable(fuzz_${name}_replay ${source} replay_main.cc)
  target_link_libraries(fuzz_${name}_replay PRIVATE vsrrt_fuzz_input ${H_LIBS})
  add_test(NAME fuzz.${name}.replay COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz.${name}.replay PROPERTIES TIMEOUT 300 ENVIRONMENT "VSRRT_FUZZ_SCRATCH=${CMAKE_CURRENT_BINARY_DIR}")

  if(VSRRT_FUZZ)
    add_executable(fuzz_${name} ${source})
    target_link_libraries(fuzz_${name} PRIVATE vsrrt_fuzz_input ${H_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(vsrrt_fuzzers fuzz_${name})
  endif()
  string(REPLACE ";" " " seed_text "${seed_files}")
  file(APPEND "${VSRRT_FUZZ_LIST}" "${name} ${seed_text}\n")
endfunction()

vsrrt_fuzz_harness(pcd LIBS vsrrt_perception
                   SHARED_SEEDS pcl/table_scene_mug_stereo_textured.pcd mosd/learn0.pcd)
vsrrt_fuzz_harness(scene LIBS vsrrt_sim SEEDS scenes/tabletop.yaml)
vsrrt_fuzz_harness(mission_config LIBS vsrrt_pipeline SEEDS configs/servo_depth_from_perception.yaml)
vsrrt_fuzz_harness(moveit_scene LIBS vsrrt_planning
                   SHARED_SEEDS mbm-baxter/hard_scene0007.yaml mbm-panda/cage_panda/scene0001.yaml)
vsrrt_fuzz_harness(moveit_request LIBS vsrrt_planning
                   SHARED_SEEDS mbm-baxter/hard_request0007.yaml mbm-panda/cage_panda/request0001.yaml)
vsrrt_fuzz_harness(homography LIBS vsrrt_servo
                   SHARED_SEEDS oxford-graf/H_graf1_to_graf2.txt oxford-graf/H_graf1_to_graf3.txt)
vsrrt_fuzz_harness(obstacles LIBS vsrrt_planning)
vsrrt_fuzz_harness(urdf LIBS vsrrt_robot SEEDS models/baxter/baxter.urdf
                   SHARED_SEEDS baxter/baxter.urdf panda/panda.urdf)
vsrrt_fuzz_harness(image LIBS vsrrt_common SHARED_SEEDS oxford-graf/graf1.png)
vsrrt_fuzz_harness(srdf LIBS vsrrt_robot SEEDS models/baxter/baxter.srdf SHARED_SEEDS baxter/baxter.srdf)
vsrrt_fuzz_harness(robot_config LIBS vsrrt_pipeline SEEDS configs/robots/baxter.yaml configs/robots/panda.yaml)
# Mesh inputs start with a byte that picks the extension, so the corpus is made for it (no raw seed files).
vsrrt_fuzz_harness(mesh LIBS vsrrt_robot)
