# Paper Fig. 6d: number of samples N (the paper goes to 500; 200 keeps the sweep near 30 min on 2 cores).
# 3 s walk-straight runs (configs/walk.yaml, goal (1, 0)), 10 seeds, MuJoCo and ODE plants, with the
# planner model's Newton solver at 3 iterations (the paper's solver; walk.yaml now plans with CG 4).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3, model.planner_solver.solver=newton, model.planner_solver.iterations=3]
plants: [mujoco, ode]
grid:
  planner.samples: [5, 10, 20, 40, 100, 200]
