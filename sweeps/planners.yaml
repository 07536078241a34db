# The planners (planner.algorithm) side by side at an equal budget of 30 rollouts per control step
# (planner.samples x refinements): mppi and predictive sampling 30 x 1, cem 15 x 2, annealed mppi
# 10 x 3. Every other field is each task's own config; 10 seeds; one rollout thread per run
# (results do not depend on the thread count). `wbmppi plot` draws cost and successes per planner.
configs:
  walk: ../configs/walk.yaml
  box_push_forward: ../configs/box_push_forward.yaml
  box_push_right: ../configs/box_push_right.yaml
  box_climb: ../configs/box_climb.yaml
  stairs: ../configs/stairs.yaml
seeds: 10
set: [run.stop_on_fall=true]
variants:
  mppi: [planner.algorithm=mppi]
  predictive_sampling: [planner.algorithm=predictive_sampling]
  cem: [planner.algorithm=cem, planner.samples=15, planner.cem.iterations=2]
  annealed_mppi: [planner.algorithm=annealed_mppi, planner.samples=10, planner.annealed.iterations=3]
