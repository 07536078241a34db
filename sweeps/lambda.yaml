# Paper Fig. 6b: temperature lambda of the (min-max normalised) MPPI weights.
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3]
grid:
  planner.lambda: [0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3]
