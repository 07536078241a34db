# Paper Fig. 6b: temperature lambda of the (min-max normalised) MPPI weights.
# 3 s walk-straight runs (configs/walk.yaml, goal (1, 0)), 10 seeds, MuJoCo and ODE plants, with the
# planner model's Newton solver at 3 iterations (the paper's solver; walk.yaml now plans with CG 4).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3, model.planner_solver.solver=newton, model.planner_solver.iterations=3]
plants: [mujoco, ode]
grid:
  planner.lambda: [0.005, 0.02, 0.05, 0.1, 0.2, 0.3]
