#!/usr/bin/env bash
# unitree_legged_msgs as a ROS 1 peer sees it: the MD5 sums of LowCmd and LowState, computed by
# ROS's own tools (rosmsg, i.e. genmsg, over ros/unitree_legged_msgs) and by gencpp into the C++
# headers the transport is built with, equal the sums in the generated code that Unitree's ROS 1
# packages publish for their definitions. A definition that differs by one field name gets another
# sum: the check has teeth. Skipped (77) without ROS 1.
set -euo pipefail
build=$1 src=$2
[ -x /usr/bin/rosmsg ] && [ -f "$build/ros1py/unitree_legged_msgs/msg/__init__.py" ] || exit 77
export PYTHONPATH=$build/ros1py ROS_PACKAGE_PATH=$src/ros:/usr/share ROS_HOME=$(mktemp -d)
declare -A published=([LowCmd]=7a33b01032a894134df9b65b5cd356d1
                      [LowState]=481f8a83f729a25e7cc170da192f80f9)
fail=0
for m in LowCmd LowState; do
  rosmsg_sum=$(rosmsg md5 "unitree_legged_msgs/$m" 2>/dev/null | tail -1)
  cpp_sum=$(grep -A5 "struct MD5Sum< ::unitree_legged_msgs::${m}_" \
              "$build/ros1msgs/unitree_legged_msgs/$m.h" | grep -o -m1 "[0-9a-f]\{32\}" | tr -d '"')
  echo "$m: published ${published[$m]}  rosmsg $rosmsg_sum  gencpp $cpp_sum"
  [ "$rosmsg_sum" = "${published[$m]}" ] && [ "$cpp_sum" = "${published[$m]}" ] || fail=1
done
# One field renamed (MotorCmd.Kp -> kp): LowCmd's sum changes.
tmp=$(mktemp -d)
mkdir -p "$tmp/unitree_legged_msgs"
cp -r "$src/ros/unitree_legged_msgs/." "$tmp/unitree_legged_msgs/"
sed -i 's/^float32 Kp$/float32 kp/' "$tmp/unitree_legged_msgs/msg/MotorCmd.msg"
changed=$(/usr/bin/python3 - "$tmp/unitree_legged_msgs/msg" <<'PY'
import os, sys
import genmsg, genmsg.msg_loader as ml
d = sys.argv[1]
ctx = ml.MsgContext.create_default()
spec = ml.load_msg_from_file(ctx, os.path.join(d, "LowCmd.msg"), "unitree_legged_msgs/LowCmd")
ml.load_depends(ctx, spec, {"unitree_legged_msgs": [d]})
print(genmsg.compute_md5(ctx, spec))
PY
)
echo "LowCmd with MotorCmd.kp: $changed"
[ "$changed" != "${published[LowCmd]}" ] || fail=1
rm -rf "$tmp" "$ROS_HOME"
exit $fail
