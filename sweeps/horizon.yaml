# Paper Fig. 6c: horizon T in planner steps of 0.01 s (knots stay 4: one cubic over the horizon).
# 3 s walk-straight runs (configs/walk.yaml, goal (1, 0)), 10 seeds, MuJoCo and ODE plants, with the
# planner model's Newton solver at 3 iterations (the paper's solver; walk.yaml now plans with CG 4).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3, model.planner_solver.solver=newton, model.planner_solver.iterations=3]
plants: [mujoco, ode]
grid:
  planner.horizon: [5, 10, 20, 40, 60, 100]
