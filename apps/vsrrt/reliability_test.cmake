# CTest driver for issue 11's reliability regressions through the program (cmake -P):
#   -DVSRRT=<the vsrrt program> -DOUT=<a scratch folder> -DCASE=<case> -DFINDINGS=<fuzz/findings>
#   -DDATA_LIMIT_KB=<RLIMIT_DATA of each run in KB; 0 = none (a sanitized build reserves terabytes)>
#   bad_input_limits: issue 11's three inputs and their kin (fuzz/findings/pcd, fuzz/findings/moveit_scene):
#                     each exits 2 with the field named on stderr, writes nothing, and stays under the data
#                     limit (200 MB: the points a header claims are refused before they are allocated).
#   determinism:      seeds 0-2 through `vsrrt batch --jobs 1` and `--jobs 2`, and seed 1 through `vsrrt run`,
#                     give the same run.json, wall-clock times aside.
#   faults:           seed 0 without faults, with a stuck joint and a lagging, biased arm, with an
#                     unreachable goal, with the wrist image frozen from image 5, with an object passing
#                     through the whole wrist view (without and with the servo's occlusion hold), with a
#                     texture-less target and with every pedestal frame lost (a `faults:` config section;
#                     the frozen camera and the occluder without a hold must fail the servo, the hold must
#                     succeed, the lost frames fail perception): each ends in success or a named stage
#                     status (exit 0 or 1, run.json written), touches nothing, and no commanded joint step
#                     is over its velocity limit x the control period (never a jump).
cmake_minimum_required(VERSION 3.19)  # string(JSON)

function(fail)
  message(FATAL_ERROR "vsrrt reliability test (${CASE}): ${ARGN}")
endfunction()

# Runs vsrrt with ARGN under the data limit; sets code and err in the caller.
function(run_limited)
  set(command "${VSRRT}")
  foreach(a ${ARGN})
    string(APPEND command " '${a}'")
  endforeach()
  if(DATA_LIMIT_KB GREATER 0)
    set(command "ulimit -d ${DATA_LIMIT_KB} && exec ${command}")
  endif()
  execute_process(COMMAND /bin/sh -c "${command}" RESULT_VARIABLE c OUTPUT_VARIABLE o ERROR_VARIABLE e)
  set(code "${c}" PARENT_SCOPE)
  set(err "${e}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

if(CASE STREQUAL "bad_input_limits")
  set(request "${OUT}/request.yaml")
  file(WRITE "${request}" "group_name: left_arm\ngoal_constraints:\n  - joint_constraints:\n      - {joint_name: left_s0, position: 0.1}\n")
  # input | subcommand | option | what stderr must say
  set(cases
      "pcd/issue11_points_over_limit.pcd|segment|--cloud|header field POINTS = 268435455 is over the limit"
      "pcd/issue11_compressed_body_too_small.pcd|segment|--cloud|binary_compressed body of 1 bytes cannot unpack to the 16000000 bytes"
      "pcd/issue11_dimensions_overflow.pcd|segment|--cloud|header field WIDTH = 4294967296 is larger than 4294967295"
      "pcd/size_wraps_int.pcd|segment|--cloud|header field SIZE = 4294967300 is larger than 8"
      "moveit_scene/issue11_objects_not_maps.yaml|plan|--moveit-scene|collision_objects[0]: must be a map of fields, got '42'"
      "moveit_scene/issue11_dimensions_not_numbers.yaml|plan|--moveit-scene|primitives[0].dimensions: '[0.2]' is not a number"
      "moveit_scene/primitive_not_a_map.yaml|plan|--moveit-scene|primitives[0]: must be a map of fields, got 'box'"
      "moveit_scene/names_not_text.yaml|plan|--moveit-scene|: name: expected a name (text), got '[a, b]'")
  set(i 0)
  foreach(entry IN LISTS cases)
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 input)
    list(GET parts 1 command)
    list(GET parts 2 command_flag)
    list(GET parts 3 expected)
    math(EXPR i "${i} + 1")
    set(args ${command} ${command_flag} "${FINDINGS}/${input}")
    if(command STREQUAL "plan")
      list(APPEND args --moveit-request "${request}")
    endif()
    run_limited(${args} --out "${OUT}/${i}")
    message(STATUS "${input}: exit ${code}: ${err}")
    if(NOT code EQUAL 2)
      fail("${input}: exit ${code}, expected 2 (bad input); stderr: ${err}")
    endif()
    string(FIND "${err}" "${expected}" at)
    string(FIND "${err}" "${FINDINGS}/${input}" named)
    if(at EQUAL -1 OR named EQUAL -1)
      fail("${input}: stderr does not name the file and say '${expected}': ${err}")
    endif()
    if(EXISTS "${OUT}/${i}")
      fail("${input}: wrote ${OUT}/${i}")
    endif()
  endforeach()

elseif(CASE STREQUAL "determinism")
  # The run.json of a seed without its wall-clock times (and the planning stage's "in N ms").
  function(record_without_times path result)
    file(READ "${path}" json)
    foreach(key wall_time_s planning_time_s planning_stage_time_s)
      string(JSON json REMOVE "${json}" ${key})
    endforeach()
    string(JSON json REMOVE "${json}" plan planning_time_s)
    string(JSON json REMOVE "${json}" plan simplify_time_s)
    string(JSON json REMOVE "${json}" perception time_ms)
    string(JSON json REMOVE "${json}" perception segmentation time_ms)
    string(JSON stages LENGTH "${json}" stages)
    math(EXPR last "${stages} - 1")
    foreach(k RANGE ${last})
      string(JSON json REMOVE "${json}" stages ${k} time_s)
    endforeach()
    string(REGEX REPLACE "in [0-9.]+ ms" "in (time) ms" json "${json}")
    set(${result} "${json}" PARENT_SCOPE)
  endfunction()

  # Fails with a diff when the records `a` and `b` (named `name_a`, `name_b`) differ.
  function(expect_same a b name_a name_b what)
    if(NOT a STREQUAL b)
      file(WRITE "${OUT}/${name_a}.json" "${a}")
      file(WRITE "${OUT}/${name_b}.json" "${b}")
      execute_process(COMMAND diff "${OUT}/${name_a}.json" "${OUT}/${name_b}.json" OUTPUT_VARIABLE d)
      fail("${what}:\n${d}")
    endif()
  endfunction()

  foreach(jobs 1 2)
    execute_process(COMMAND "${VSRRT}" batch --seeds 0-2 --jobs ${jobs} --no-report --out "${OUT}/jobs${jobs}"
                    RESULT_VARIABLE code ERROR_VARIABLE err)
    if(NOT code EQUAL 0 AND NOT code EQUAL 1)
      fail("batch --jobs ${jobs} exited ${code}: ${err}")
    endif()
  endforeach()
  execute_process(COMMAND "${VSRRT}" run --seed 1 --quiet --no-report --out "${OUT}/run1"
                  RESULT_VARIABLE code ERROR_VARIABLE err)
  if(NOT code EQUAL 0 AND NOT code EQUAL 1)
    fail("run --seed 1 exited ${code}: ${err}")
  endif()
  foreach(seed 0 1 2)
    record_without_times("${OUT}/jobs1/seed_000${seed}/run.json" one)
    record_without_times("${OUT}/jobs2/seed_000${seed}/run.json" two)
    expect_same("${one}" "${two}" seed${seed}_jobs1 seed${seed}_jobs2
                "seed ${seed}: run.json differs between --jobs 1 and --jobs 2")
    set(alone_too "")
    if(seed EQUAL 1)
      set(alone_too " and from vsrrt run")
      record_without_times("${OUT}/run1/run.json" alone)
      expect_same("${one}" "${alone}" seed1_batch seed1_run "seed 1: run.json differs between vsrrt batch and vsrrt run")
    endif()
    # What is compared must tell seeds apart (a comparison of nothing would pass).
    if(DEFINED previous AND one STREQUAL previous)
      fail("seed ${seed} has the same record as the seed before it: the comparison compares nothing")
    endif()
    set(previous "${one}")
    string(JSON status GET "${one}" status)
    string(LENGTH "${one}" length)
    message(STATUS "seed ${seed}: run.json the same with --jobs 1 and 2${alone_too} (${length} characters, status ${status})")
  endforeach()

elseif(CASE STREQUAL "faults")
  # name ! faults section ! the status the run must end in (a regular expression) [! more config]
  set(occluder "{wrist_occluder: {start_s: 0.5, duration_s: 1.0, coverage: 1.0}}")
  set(cases
      "none!{}!^(success|servo: .*|scoring: .*)$"
      "stuck_lagging_biased!{stuck_joint: left_w1, actuator_lag_s: 0.05, actuator_bias_deg: 0.5}!^(success|servo: .*|scoring: .*)$"
      "unreachable_goal!{unreachable_goal: true}!^calibration: "
      "frozen_wrist_image!{wrist_image_frozen_after: 5}!^servo: "
      "occluder_no_hold!${occluder}!^servo: too_few_matches after "
      "occluder_hold!${occluder}!^success$!servo: {servo: {occlusion_hold_s: 3.0}}"
      "texture_less_target!{texture_less_target: true}!^(success|servo: .*|scoring: .*)$"
      "depth_frames_all_lost!{depth_frames_dropped: 3}!^perception: frames_lost: none of 3 pedestal frames had depth")
  foreach(entry IN LISTS cases)
    string(REPLACE "!" ";" parts "${entry}")
    list(GET parts 0 name)
    list(GET parts 1 faults)
    list(GET parts 2 expected)
    set(more "")
    list(LENGTH parts n)
    if(n GREATER 3)
      list(GET parts 3 more)
    endif()
    file(WRITE "${OUT}/${name}.yaml" "faults: ${faults}\n${more}\n")
    execute_process(COMMAND "${VSRRT}" run --seed 0 --quiet --no-report --config "${OUT}/${name}.yaml"
                            --out "${OUT}/${name}" RESULT_VARIABLE code ERROR_VARIABLE err)
    if(NOT code EQUAL 0 AND NOT code EQUAL 1)
      fail("${name}: exit ${code}, expected 0 or 1 (a named status): ${err}")
    endif()
    file(READ "${OUT}/${name}/run.json" json)
    string(JSON status GET "${json}" status)
    string(JSON collisions GET "${json}" collisions)
    string(JSON ratio GET "${json}" max_step_velocity_ratio)
    string(JSON recorded GET "${json}" parameters faults)
    message(STATUS "${name}: exit ${code}, status '${status}', collisions ${collisions}, max step / (v_max T) ${ratio}")
    if(NOT status MATCHES "${expected}")
      fail("${name}: status '${status}' does not match '${expected}'")
    endif()
    if(NOT collisions EQUAL 0)
      fail("${name}: ${collisions} collisions")
    endif()
    if(ratio GREATER 1.0)
      fail("${name}: a commanded joint step was ${ratio} x velocity limit x period (a jump)")
    endif()
    if(name STREQUAL "none" AND NOT ratio GREATER 0.05)
      fail("none: max step ratio ${ratio}: the arm moved, so the measure measures nothing")
    endif()
    if(name STREQUAL "stuck_lagging_biased" AND NOT recorded MATCHES "\"stuck_joint\" *: *\"left_w1\"")
      fail("${name}: the faults are not in run.json's parameters: ${recorded}")
    endif()
    # The occlusion: the fault and the hold recorded, the servo held (and, with the hold, resumed).
    if(name MATCHES "^occluder")
      string(JSON start GET "${json}" parameters faults wrist_occluder start_s)
      string(JSON hold GET "${json}" parameters servo servo occlusion_hold_s)
      string(JSON held GET "${json}" servo_held_images)
      message(STATUS "${name}: wrist_occluder.start_s ${start}, occlusion_hold_s ${hold}, ${held} images held")
      if(NOT start EQUAL 0.5 OR held LESS 3)
        fail("${name}: run.json records start_s ${start} and ${held} held images (expected 0.5 and >= 3)")
      endif()
      if(name STREQUAL "occluder_hold" AND (NOT hold EQUAL 3 OR held LESS 10))
        fail("${name}: occlusion_hold_s ${hold}, ${held} held images: the hold did not hold through the occlusion")
      endif()
    endif()
    if(name STREQUAL "depth_frames_all_lost")
      string(JSON lost GET "${json}" pedestal_frames_lost)
      if(NOT lost EQUAL 3)
        fail("${name}: pedestal_frames_lost = ${lost}, expected 3")
      endif()
    endif()
  endforeach()

else()
  fail("unknown CASE '${CASE}'")
endif()
