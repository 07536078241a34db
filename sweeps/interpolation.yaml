# Paper Fig. 5: control interpolation on the trot (walk straight to (1, 0)) and on the box climb.
# 3 s runs, 10 seeds; one rollout thread per run (results do not depend on the thread count).
configs:
  trot: ../configs/walk.yaml
  climb: ../configs/box_climb.yaml
seeds: 10
set: [run.duration_s=3, run.stop_on_fall=true]
grid:
  planner.interpolation: [direct, zero, linear, cubic]
