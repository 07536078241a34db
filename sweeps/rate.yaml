# Paper Fig. 6a: planning rate (synchronous mode: the plan is replaced every 1/rate s of plant time).
configs: {walk: ../configs/walk.yaml}
seeds: 10
set: [run.duration_s=3]
grid:
  planner.rate_hz: [10, 25, 50, 75, 100, 150, 200, 250]
