#!/usr/bin/env bash
# Installs every Debian package vsrrt needs to build, test and run.
# Idempotent: when everything is present it only checks (no network, under a second).
# Usage: scripts/install-deps.sh            (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git
  # core libraries
  libeigen3-dev libfmt-dev libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  # robot model: URDF parsing, meshes (assimp), convex hulls (qhull), SRDF (tinyxml2), KDL (test oracle),
  # FCL (test oracle / baseline)
  liburdfdom-dev liburdfdom-headers-dev libassimp-dev libqhull-dev libtinyxml2-dev liborocos-kdl-dev libfcl-dev
  # simulation: MuJoCo with headless rendering through EGL (Mesa surfaceless) or OSMesa
  libmujoco-dev libqhull-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgles-dev libosmesa6-dev
  # perception, planning, servo (OctoMap: perception's occupancy-map obstacles, issue 15)
  libpcl-dev liboctomap-dev libompl-dev libvisp-dev libopencv-dev libopencv-contrib-dev
  # planning at speed: SIMD collision checking (Google Highway), k-d trees (nanoflann)
  libhwy-dev libnanoflann-dev
  # the ROS 1 layer (ros/, docs/ROS.md; CMake skips it when these are missing or with -DVSRRT_ROS=OFF):
  # roscore, roscpp, rosbag, tf2, cv_bridge, the message types, gencpp and the robot_state_publisher node
  ros-core-dev libroscpp-dev librostest-dev librosbag-dev python3-rosbag libtf2-ros-dev libtf2-msgs-dev
  libcv-bridge-dev libpcl-conversions-dev libsensor-msgs-dev libgeometry-msgs-dev libtrajectory-msgs-dev
  libvisualization-msgs-dev libros-rosgraph-msgs-dev ros-message-generation python3-genmsg python3-gencpp
  librobot-state-publisher-dev ros-robot-state-publisher python3-roslaunch
  # the Python module (python/, docs/PYTHON.md; CMake skips it when these are missing or with -DVSRRT_PYTHON=OFF)
  pybind11-dev python3-dev python3-numpy python3-pytest
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # helper scripts (scripts/*.sh read the JSON outputs)
  jq
  # the run report's test renders report.html in a headless browser (/usr/bin/chromium)
  chromium
  # reliability (docs/RELIABILITY.md): make fuzz builds the libFuzzer harnesses with clang;
  # scripts/reliability/*.sh measure time and memory with GNU time
  clang-14 libfuzzer-14-dev libclang-rt-14-dev time
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
