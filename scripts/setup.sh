#!/usr/bin/env bash
# Installs the Debian packages wbmppi needs, if any are missing. Idempotent; needs root (or sudo).
set -euo pipefail

PACKAGES=(
  g++ cmake make pkg-config
  libmujoco-dev libqhull-dev     # MuJoCo 2.2.2 (its CMake config names qhull's include folder)
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libmujoco-samples               # MuJoCo's own models: the humanoid (configs/humanoid_stand.yaml)
  libgtest-dev libgmock-dev libbenchmark-dev
  liblcm-dev liblcm-bin iproute2  # robot bridge (lcm-gen, lcm-logger); ip for the bridge tests' netns
  python3 python3-matplotlib      # wbmppi plot
  python3-dev python3-numpy pybind11-dev python3-pybind11  # the Python module (python/)
  libode-dev                      # the second plant engine (plant.engine: ode)
  libosmesa6-dev ffmpeg           # headless video (wbmppi run --video, wbmppi render)
  libglfw3-dev libgl-dev xvfb xauth  # wbmppi view (and its test under xvfb-run, which needs xauth)
  slurmctld slurmd slurm-client munge  # sweep --executor slurm: its test starts a one-node Slurm
  cyclonedds-dev cyclonedds-tools      # DDS transport (Unitree unitree_sdk2 topics, ROS 2 messages); idlc
  ros-core-dev libtf2-msgs-dev python3-tf2-msgs python3-rostest rviz  # ROS 1: roscpp, gencpp, roscore, RViz
  python3-nav-msgs python3-diagnostic-msgs python3-visualization-msgs  # rostopic decodes what the tests read
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get install -y --no-install-recommends "${missing[@]}" ||
  { $SUDO apt-get update && $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; }
