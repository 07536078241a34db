# Paper Fig. 5: control interpolation on the trot (walk straight to (1, 0)) and on the box climb.
# Each task runs for its own config's duration (walk 6 s; box climb 18 s: onto the box, stand, off the
# far side; 3 s ended the climb before it began), 10 seeds; one rollout thread per run (results do not
# depend on the thread count). A run that falls is charged its fallen state's cost for the rest.
configs:
  trot: ../configs/walk.yaml
  climb: ../configs/box_climb.yaml
seeds: 10
set: [run.stop_on_fall=true]
grid:
  planner.interpolation: [direct, zero, linear, cubic]
