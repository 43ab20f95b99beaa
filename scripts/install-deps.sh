#!/usr/bin/env bash
# Installs every Debian 12 package sarpd needs to build, test and run.
# Runs apt-get directly as root and through sudo otherwise. Idempotent: packages already present
# are left alone, and apt-get update runs only when something is missing.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-format
  # hardening (issue 10, docs/hardening.md): ccache lets CI's clean clones reuse the last build's
  # objects; clang with libFuzzer (libclang-rt-14-dev) builds the fuzz targets; llvm-symbolizer
  # (llvm) gives the sanitizers' reports their file and line
  ccache clang libclang-rt-14-dev llvm
  # core libraries (see README, "Dependencies")
  libeigen3-dev libopencv-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libspdlog-dev libfmt-dev
  libceres-dev  # the hand-eye calibration's solve (eq. 10)
  libboost-math-dev  # the user study's paired t-tests: Student's t of Boost.Math (docs/study.md)
  libjemalloc-dev  # the programs' allocator: no growth by fragmentation (docs/hardening.md, "Soak")
  # rendering: OpenGL 3.3 through libepoxy, EGL headless (Mesa llvmpipe here), GLFW windows,
  # Assimp for STL/OBJ/DAE meshes; Xvfb for window tests without a display
  libepoxy-dev libegl-dev libegl1-mesa-dev libgl-dev libgl1-mesa-dri libegl-mesa0 libglfw3-dev
  libassimp-dev xvfb xauth
  # `sarpd view` (issue 9): Dear ImGui for its panel; xdotool sends X key events in its test
  libimgui-dev xdotool
  # the demo's report: PLplot for PNG plots (pngcairo device)
  libplplot-dev plplot-driver-cairo
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  python3  # the CLI tests check JSON output with an independent Python reference
  ffmpeg  # ffprobe: the CLI test checks that the demo's video is H.264 with FFmpeg's own reader
  # ROS 1 (src/ros, docs/ros.md): roscpp and the messages through pkg-config, topic_tools'
  # ShapeShifter for the any-type delay relay; roscore, roslaunch, rosbag, and rospy with the
  # messages' Python side for the ROS integration tests; iproute2 for their two-host test
  ros-base-dev librosbag-dev
  # rosbag's C++ API without playing (sarpd_bag_to_dataset): its header includes pluginlib's,
  # which include Debian's class_loader 2, rcpputils, rcutils and ament_index_cpp
  pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
  libtopic-tools-dev libsensor-msgs-dev libgeometry-msgs-dev libstd-msgs-dev
  ros-core python3-rospy python3-rostopic python3-roslaunch python3-rosbag iproute2
  # dVRK's crtk_msgs (operating_state) is in no Debian package: its C++ header is generated from
  # src/ros/msg/ by ROS's own generator
  python3-gencpp python3-genmsg
  python3-sensor-msgs python3-geometry-msgs python3-std-msgs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo)
else
  echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
