# Each planner at its own noise scale on the Go1's ball dribble (configs/ball_dribble.yaml, 30 s
# runs): the planners of sweeps/planners.yaml (30 rollouts per control step) with the Go1's sigma
# scaled by 0.25, 0.5, 1 and 2 (levels); 3 seeds (a dribble run costs five walks). One rollout
# thread per run, stopping on a fall. docs/PLANNERS.md has the table, measured with the ball's
# position term (box_position) that the config had then; the set below keeps it.
configs:
  ball_dribble: ../configs/ball_dribble.yaml
seeds: 3
set: [run.stop_on_fall=true, "task.costs[7].residual=box_position"]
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
