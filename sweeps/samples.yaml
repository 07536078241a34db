# Paper Fig. 6d: number of samples N.
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3]
grid:
  planner.samples: [5, 10, 20, 30, 40, 60, 100, 200, 500]
