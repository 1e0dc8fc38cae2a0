# CTest driver for robots from their files (cmake -P): -DVSRRT=<the vsrrt program> -DOUT=<a scratch folder>
# -DCASE=<case> -DSHARED=<../shared/data> -DPACKAGES=<a folder holding moveit_resources_panda_description>
# -DSOURCE=<the source tree>.
#   moveit_panda:  vsrrt plan --urdf/--srdf/--package-path on a MotionBenchMaker Panda problem: exit 0,
#                  plan.json with status success and the group from the request.
#   panda_stages:  render, segment and plan with --robot configs/robots/panda.yaml --seed 3: exit 0 each,
#                  their outputs written.
#   bad_robot:     a robot config naming an unknown link, an SRDF naming a link the URDF lacks, a package://
#                  no path resolves: exit 2, the file and element named, nothing written.
cmake_minimum_required(VERSION 3.19)  # string(JSON)

function(fail)
  message(FATAL_ERROR "vsrrt robot test (${CASE}): ${ARGN}")
endfunction()

function(run expected)
  execute_process(COMMAND "${VSRRT}" ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "vsrrt ${ARGN}\nexit ${code}\nstdout: ${out}\nstderr: ${err}")
  if(NOT code EQUAL ${expected})
    fail("'vsrrt ${ARGN}' exited ${code}, expected ${expected}: ${err}")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

if(NOT EXISTS "${SHARED}/panda/panda.urdf")
  message(STATUS "SKIP: ${SHARED} is missing")  # the recorded data is not on every machine
  return()
endif()
file(REMOVE_RECURSE "${OUT}")
set(P ${SHARED}/mbm-panda/box_panda)

if(CASE STREQUAL "moveit_panda")
  run(0 plan --urdf ${SHARED}/panda/panda.urdf --srdf ${SHARED}/panda/panda.srdf --package-path ${PACKAGES}
      --moveit-scene ${P}/scene0001.yaml --moveit-request ${P}/request0001.yaml --out ${OUT})
  file(READ "${OUT}/plan.json" json)
  string(JSON status GET "${json}" status)
  string(JSON group GET "${json}" group)
  if(NOT status STREQUAL "success" OR NOT group STREQUAL "panda_arm")
    fail("plan.json: status '${status}', group '${group}'")
  endif()
  if(NOT EXISTS "${OUT}/trajectory.json")
    fail("no trajectory.json")
  endif()
elseif(CASE STREQUAL "panda_stages")
  set(robot --robot ${SOURCE}/configs/robots/panda.yaml --package-path ${PACKAGES} --seed 3)
  run(0 render ${robot} --out ${OUT}/render)
  run(0 segment ${robot} --out ${OUT}/segment)
  run(0 plan ${robot} --out ${OUT}/plan)
  foreach(file render/wrist.png render/ground_truth.json segment/obstacles.json plan/plan.json plan/path.png)
    if(NOT EXISTS "${OUT}/${file}")
      fail("${file} is missing")
    endif()
  endforeach()
  file(READ "${OUT}/plan/plan.json" json)
  string(JSON group GET "${json}" group)
  if(NOT group STREQUAL "panda_arm")
    fail("plan.json: group '${group}'")
  endif()
elseif(CASE STREQUAL "bad_robot")
  # A robot config naming a link its URDF lacks.
  file(READ "${SOURCE}/configs/robots/panda.yaml" config)
  string(REPLACE "../../" "${SOURCE}/" config "${config}")
  string(REPLACE "parent: panda_hand" "parent: panda_claw" bad "${config}")
  file(WRITE "${OUT}_config/bad_link.yaml" "${bad}")
  run(2 run --robot ${OUT}_config/bad_link.yaml --package-path ${PACKAGES} --out ${OUT}/run)
  if(NOT last_err MATCHES "bad_link.yaml" OR NOT last_err MATCHES "panda_claw")
    fail("the message does not name the file and the link: ${last_err}")
  endif()
  # An SRDF naming a link the URDF lacks.
  file(WRITE "${OUT}_config/bad.srdf" "<robot name=\"panda\"><group name=\"panda_arm\"><chain base_link=\"panda_link0\" tip_link=\"tool0\"/></group></robot>")
  run(2 plan --urdf ${SHARED}/panda/panda.urdf --srdf ${OUT}_config/bad.srdf --package-path ${PACKAGES}
      --moveit-scene ${P}/scene0001.yaml --moveit-request ${P}/request0001.yaml --out ${OUT}/plan)
  if(NOT last_err MATCHES "bad.srdf" OR NOT last_err MATCHES "tool0")
    fail("the message does not name the SRDF and the link: ${last_err}")
  endif()
  # package:// that no search path resolves (no --package-path, no ROS_PACKAGE_PATH).
  set(ENV{ROS_PACKAGE_PATH} "")
  file(WRITE "${OUT}_config/no_package.yaml" "${config}")
  file(READ "${OUT}_config/no_package.yaml" text)
  string(REPLACE "package_paths: [${SOURCE}/build/ros_packages]" "package_paths: []" text "${text}")
  file(WRITE "${OUT}_config/no_package.yaml" "${text}")
  run(2 render --robot ${OUT}_config/no_package.yaml --out ${OUT}/render)
  if(NOT last_err MATCHES "package://moveit_resources_panda_description")
    fail("the message does not name the package URI: ${last_err}")
  endif()
  if(EXISTS "${OUT}")
    fail("bad input wrote ${OUT}")
  endif()
else()
  fail("unknown case")
endif()
