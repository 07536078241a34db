# Each planner at its own noise scale on the Go1's push and climb (sweeps/planners_sigma.yaml did
# the walk): the planners of sweeps/planners.yaml (an equal budget of 30 rollouts per control step)
# with the Go1's sigma [hip, thigh, calf] = [0.06, 0.2, 0.2] rad scaled by 0.25, 0.5, 1 and 2
# (levels); 3 seeds. One rollout thread per run, stopping on a fall. docs/PLANNERS.md has the table.
configs:
  box_push_forward: ../configs/box_push_forward.yaml
  box_climb: ../configs/box_climb.yaml
seeds: 3
set: [run.stop_on_fall=true]
variants:
  mppi: [planner.algorithm=mppi]
  predictive_sampling: [planner.algorithm=predictive_sampling]
  cem: [planner.algorithm=cem, planner.samples=15, planner.cem.iterations=2]
  annealed_mppi: [planner.algorithm=annealed_mppi, planner.samples=10, planner.annealed.iterations=3]
levels:
  sigma_x0.25: ["planner.sigma=[0.015, 0.05, 0.05]"]
  sigma_x0.5: ["planner.sigma=[0.03, 0.1, 0.1]"]
  sigma_x1: ["planner.sigma=[0.06, 0.2, 0.2]"]
  sigma_x2: ["planner.sigma=[0.12, 0.4, 0.4]"]
