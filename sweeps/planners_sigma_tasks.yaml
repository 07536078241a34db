# Each planner at its own noise scale on two of the tasks beyond walking: the arm's block push
# (configs/arm_push.yaml) and the humanoid's reach (configs/humanoid_reach.yaml), both with sigma
# 0.1 rad on every joint target, scaled by 0.25, 0.5, 1 and 2 (levels). The budget of
# sweeps/planners.yaml: 30 rollouts per control step for each planner. One rollout thread per run.
# docs/PLANNERS.md has the table: each planner at the scale that served it best.
configs:
  arm_push: ../configs/arm_push.yaml
  humanoid_reach: ../configs/humanoid_reach.yaml
seeds: 5
set: [planner.threads=1]
variants:
  mppi: [planner.algorithm=mppi, planner.samples=30]   # the reach's config plans with 16
  predictive_sampling: [planner.algorithm=predictive_sampling, planner.samples=30]
  cem: [planner.algorithm=cem, planner.samples=15, planner.cem.iterations=2]
  annealed_mppi: [planner.algorithm=annealed_mppi, planner.samples=10, planner.annealed.iterations=3]
levels:
  sigma_x0.25: ["planner.sigma=[0.025]"]
  sigma_x0.5: ["planner.sigma=[0.05]"]
  sigma_x1: ["planner.sigma=[0.1]"]
  sigma_x2: ["planner.sigma=[0.2]"]
