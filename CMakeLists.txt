cmake_minimum_required(VERSION 3.25)
project(vsrrt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings everywhere; errors on CI (CI=true in the environment) or with -DVSRRT_WERROR=ON.
option(VSRRT_WERROR "Treat warnings as errors" OFF)
if("$ENV{CI}" STREQUAL "true")
  set(VSRRT_WERROR ON)
endif()
add_compile_options(-Wall -Wextra -Wno-deprecated-copy -Wno-class-memaccess)
if(VSRRT_WERROR)
  add_compile_options(-Werror)
endif()

# Eigen's classes the way Debian's PCL (C++14) and FCL (C++11) were compiled: EIGEN_MAKE_ALIGNED_OPERATOR_NEW gives
# them a class operator new/delete. Under C++17 Eigen would leave those out, so a PCL object made inside
# libpcl (the class's operator new) and destroyed through a destructor instantiated here (the global
# operator delete) mixes the two: AddressSanitizer's alloc-dealloc-mismatch in ICP's
# CorrespondenceRejectorMedianDistance (docs/RELIABILITY.md, Sanitizers). One ABI for both sides.
add_compile_definitions(EIGEN_HAS_CXX17_OVERALIGN=0)

# Sanitizers (make sanitize: address,undefined) and libFuzzer instrumentation (make fuzz, with clang); see
# docs/RELIABILITY.md. Eigen uses its own aligned allocator under ASan while Debian's PCL does not, so a
# cloud allocated in libpcl and freed here looks like a heap-buffer-overflow: EIGEN_MALLOC_ALREADY_ALIGNED.
set(VSRRT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
option(VSRRT_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(VSRRT_SANITIZE)
  add_compile_options(-fsanitize=${VSRRT_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=${VSRRT_SANITIZE})
endif()
if(VSRRT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "VSRRT_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link -Wno-unknown-warning-option)
endif()

# Where the program finds models/ and scenes/ at run time (the env var VSRRT_DATA_DIR overrides).
set(VSRRT_DATA_DIR "${CMAKE_SOURCE_DIR}" CACHE PATH "Folder holding models/ and scenes/")
# Recorded third-party data for tests (CI has it there; tests skip when it is missing).
set(VSRRT_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Recorded data for tests")
# A ROS-style package folder for the Panda of configs/robots/panda.yaml: package://moveit_resources_panda_description
# is the recorded copy of MoveIt's test Panda (its URDF names its meshes that way).
if(EXISTS "${VSRRT_SHARED_DATA_DIR}/panda/panda.urdf")
  file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/ros_packages")
  file(CREATE_LINK "${VSRRT_SHARED_DATA_DIR}/panda" "${CMAKE_BINARY_DIR}/ros_packages/moveit_resources_panda_description"
       SYMBOLIC)
endif()

# Unity build (CMake's UNITY_BUILD, 8 sources per batch): each batch parses the heavy headers (Eigen, PCL,
# OpenCV, nlohmann::json, CLI11) once instead of once per file, which halves a fresh build of the program
# (README: "a first demo in minutes"). Test programs are compiled file by file (vsrrt_add_test: their
# files repeat helper names). -DVSRRT_UNITY_BUILD=OFF compiles every file alone.
option(VSRRT_UNITY_BUILD "Compile the libraries and programs in batches of 8 sources" ON)
set(CMAKE_UNITY_BUILD ${VSRRT_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)
enable_testing()

# vsrrt_add_test(NAME src.cc LIBS ...): one GoogleTest program, its tests registered with ctest.
function(vsrrt_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    VSRRT_SHARED_DATA_DIR="${VSRRT_SHARED_DATA_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(vsrrt/common)
add_subdirectory(vsrrt/robot)
add_subdirectory(vsrrt/sim)
foreach(stage perception planning servo pipeline)
  if(EXISTS "${CMAKE_SOURCE_DIR}/vsrrt/${stage}/CMakeLists.txt")
    add_subdirectory(vsrrt/${stage})
  endif()
endforeach()
if(TARGET vsrrt_sim)
  add_subdirectory(apps/vsrrt)
endif()
if(TARGET vsrrt_pipeline)
  add_subdirectory(fuzz)
endif()
add_subdirectory(bench)

# The Python module `vsrrt` (python/, docs/PYTHON.md): built when pybind11 and Python's headers are found;
# -DVSRRT_PYTHON=OFF skips it.
option(VSRRT_PYTHON "Build the Python module (python/) when pybind11 is installed" ON)
if(VSRRT_PYTHON AND TARGET vsrrt)
  add_subdirectory(python)
endif()

# The ROS 1 layer (ros/, docs/ROS.md): built when Debian's ROS 1 packages are found; -DVSRRT_ROS=OFF skips it.
option(VSRRT_ROS "Build the ROS 1 layer (ros/) when its packages are installed" ON)
if(VSRRT_ROS AND TARGET vsrrt)
  add_subdirectory(ros)
endif()
