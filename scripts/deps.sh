#!/usr/bin/env bash
# Installs the Debian packages imaginav needs, only those missing. As root it runs apt-get;
# otherwise it prints the exact command and exits non-zero.
# `deps.sh --python` installs Debian's python3-torch (the libtorch version the project links),
# numpy, opencv and yaml as well (`make python`, for the PyTorch interchange and its tests).
# `deps.sh --ros` installs Debian's ROS 1 packages as well (`make ros`): roscpp, tf2_ros, the
# standard messages and their Python twins, the master, rostopic, rosbag and roslaunch.
set -euo pipefail
PACKAGES=(build-essential cmake pkg-config ccache chromium
  libeigen3-dev libcgal-dev liboctomap-dev libdynamicedt3d-dev libceres-dev libopencv-dev
  libtorch-dev libopenblas0-pthread libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
  clang clang-format clang-tidy parallel gnuplot-nox python3)
ROS_PACKAGES=(libroscpp-dev libtf2-ros-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libtf2-msgs-dev libvisualization-msgs-dev libstd-msgs-dev libros-rosgraph-msgs-dev
  python3-rosmaster python3-rostopic python3-rosbag python3-rosnode python3-rosparam
  python3-roslaunch python3-rospy python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
  python3-tf2-msgs python3-visualization-msgs python3-std-msgs python3-rosgraph-msgs)
PYTHON_PACKAGES=(python3-torch python3-numpy python3-opencv python3-yaml)
# The optional sets come without their recommendations (what the programs need is a dependency).
apt_flags=""
if [[ ${1:-} == --ros ]]; then
  PACKAGES+=("${ROS_PACKAGES[@]}")
  apt_flags="--no-install-recommends"
elif [[ ${1:-} == --python ]]; then
  PACKAGES+=("${PYTHON_PACKAGES[@]}")
  apt_flags="--no-install-recommends"
elif [[ -n ${1:-} ]]; then
  echo "deps: unknown option $1 (usage: deps.sh [--ros | --python])" >&2
  exit 2
fi
missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "deps: all ${#PACKAGES[@]} packages installed"
  exit 0
fi
# Another apt (an unattended upgrade, a second install) may hold the dpkg lock: apt waits for
# it, at most DEPS_LOCK_TIMEOUT seconds (600), instead of failing at once.
lock_wait="-o DPkg::Lock::Timeout=${DEPS_LOCK_TIMEOUT:-600}"
cmd="apt-get install -y $lock_wait $apt_flags ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "deps: missing packages: ${missing[*]}" >&2
  echo "deps: run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# shellcheck disable=SC2086
apt-get update -q $lock_wait
# shellcheck disable=SC2086
$cmd
