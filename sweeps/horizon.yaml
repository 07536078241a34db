# Paper Fig. 6c: horizon T in planner steps of 0.01 s (knots stay 4: one cubic over the horizon).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3]
grid:
  planner.horizon: [5, 10, 20, 30, 40, 50, 60, 80, 100]
