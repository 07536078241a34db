#!/usr/bin/env bash
# A screenshot of RViz (rviz/wbmppi.rviz) watching the Go1 walk over ROS 1: roscore, the
# controller and the simulated robot in a private network namespace, RViz under Xvfb.
#   bash scripts/rviz_screenshot.sh OUT.png [CONFIG] [SECONDS_INTO_THE_RUN]
# Needs root (the namespace), ROS 1, rviz, xvfb and ffmpeg (scripts/setup.sh installs them).
set -euo pipefail
out=$(realpath -m "${1:?usage: rviz_screenshot.sh OUT.png [CONFIG] [SECONDS]}")
cfg=$(realpath "${2:-configs/walk.yaml}")
at=${3:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${WBMPPI_BIN:-$root/build/wbmppi}
if [ -z "${WBMPPI_RVIZ_NETNS:-}" ]; then
  exec unshare -n env WBMPPI_RVIZ_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
work=$(mktemp -d)
export ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1 ROS_HOME=$work/ros
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
roscore -p 11311 > "$work/roscore.log" 2>&1 & pids+=($!)
for _ in $(seq 50); do rostopic list > /dev/null 2>&1 && break; sleep 0.2; done
Xvfb :77 -screen 0 1180x760x24 > "$work/xvfb.log" 2>&1 & pids+=($!)
sleep 1
DISPLAY=:77 rviz -d "$root/rviz/wbmppi.rviz" > "$work/rviz.log" 2>&1 & pids+=($!)
sleep 6  # RViz up and subscribed
"$bin" control "$cfg" --quiet --out "$work/control" --set bridge.transport=ros1 \
  > "$work/control.log" 2>&1 & pids+=($!)
"$bin" sim-robot "$cfg" --quiet --out "$work/robot" --set bridge.transport=ros1 \
  > "$work/robot.log" 2>&1 & pids+=($!)
sleep "$at"
ffmpeg -loglevel error -y -f x11grab -video_size 1180x760 -i :77 -frames:v 1 "$out"
echo "rviz_screenshot: $out (logs in $work)"
