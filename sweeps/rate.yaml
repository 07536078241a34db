# Paper Fig. 6a: planning rate (synchronous mode: the plan is replaced every 1/rate s of plant time).
# 3 s walk-straight runs (configs/walk.yaml, goal (1, 0)), 10 seeds, MuJoCo and ODE plants, with the
# planner model's Newton solver at 3 iterations (the paper's solver; walk.yaml now plans with CG 4).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3, model.planner_solver.solver=newton, model.planner_solver.iterations=3]
plants: [mujoco, ode]
grid:
  planner.rate_hz: [10, 25, 50, 100, 150, 250]
