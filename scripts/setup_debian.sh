#!/usr/bin/env bash
# Installs the Debian 12 packages vqgrasp needs to build, test and benchmark (as root, or via sudo).
# oneDNN (libdnnl-dev, VQG_WITH_ONEDNN) needs OpenCL's development files for its CMake package.
# cpp-httplib serves the labelling tool's page (VQG_WITH_LABEL, on by default).
# Only what is missing is installed; a second run does nothing.
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libopencv-core-dev libopencv-imgproc-dev
          libopencv-imgcodecs-dev libopencv-photo-dev libopencv-dnn-dev libsuitesparse-dev
          libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
          libopenmpi-dev openmpi-bin libdnnl-dev ocl-icd-opencl-dev libcpp-httplib-dev)
if [ "${VQG_WITH_PYTORCH:-0}" = 1 ]; then packages+=(python3-torch python3-numpy python3-pil); fi
# The test command (run_tests.sh): ONNX's own checker, run on every exported model,
# and the labelling page's test in a real headless browser (chromium, chromedriver, selenium).
if [ "${VQG_FOR_TESTS:-0}" = 1 ]; then
  packages+=(python3-onnx chromium chromium-driver python3-selenium)
fi
# The Python module (VQG_WITH_PYTHON; the test command builds and tests it) for /usr/bin/python3:
# pybind11 and its CMake files, the interpreter's headers, numpy, and pytest for its tests.
if [ "${VQG_WITH_PYTHON:-0}" = 1 ]; then
  packages+=(python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pytest)
fi
# The ROS 1 grasp node (VQG_WITH_ROS; the test command builds and tests it): Debian's roscpp,
# the message headers it uses, rosbag, tf2, gencpp and genpy for its service with the message
# definitions they read (ros-*-msgs: only recommended by the headers' packages), and for its
# tests roscore and rosservice (with the Python messages the service's module imports).
if [ "${VQG_WITH_ROS:-0}" = 1 ]; then
  packages+=(libroscpp-dev libstd-msgs-dev libsensor-msgs-dev libgeometry-msgs-dev
             libtrajectory-msgs-dev libvisualization-msgs-dev libtf2-ros-dev libtf2-msgs-dev
             libmessage-filters-dev librosbag-dev libros-rosgraph-msgs-dev python3-gencpp
             python3-genpy ros-std-msgs ros-geometry-msgs ros-trajectory-msgs python3-roslaunch
             python3-rosservice python3-geometry-msgs python3-trajectory-msgs)
fi
# The sanitizer and fuzzing build (run_tests.sh --sanitize): clang with its sanitizer runtimes,
# libFuzzer and its OpenMP runtime.
if [ "${VQG_WITH_CLANG:-0}" = 1 ]; then packages+=(clang-14 libclang-rt-14-dev libomp-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >&2
fi
