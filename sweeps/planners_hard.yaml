# The planners at the edge of what works, at the same budget as sweeps/planners.yaml (30 rollouts
# per control step), on harder variants of the shipped tasks (5 seeds each, for time on 2 cores):
#   walk_fast:    the walk at 0.8 m/s instead of 0.4 (same goal 1 m ahead, same 6 s);
#   climb_tall:   a 0.30 m box instead of 0.24 m (the Go1 stands 0.27 m tall), goals on top 0.06 m
#                 higher and require_height raised by the same 0.06 m;
#   stairs_steep: 0.18 m risers instead of 0.15 m (same 0.20 m treads), the top goal 0.12 m higher.
# sweeps/planners_edge.yaml goes one level further for the two planners that pass all of these.
configs:
  walk_fast: {config: ../configs/walk.yaml, set: ['task.goals[1].speed=0.8']}
  climb_tall:
    config: ../configs/box_climb.yaml
    set: ['scene.box.size=[1.0, 0.8, 0.30]', 'task.goals[1].position=[1.1, 0, 0.57]',
          'task.goals[2].position=[1.1, 0, 0.57]', run.require_height=0.51]
  stairs_steep:
    config: ../configs/stairs.yaml
    set: [scene.stairs.rise=0.18, 'task.goals[1].position=[2.1, 0, 0.99]',
          'task.goals[2].position=[2.1, 0, 0.99]']
seeds: 5
set: [run.stop_on_fall=true]
variants:
  mppi: [planner.algorithm=mppi]
  predictive_sampling: [planner.algorithm=predictive_sampling]
  cem: [planner.algorithm=cem, planner.samples=15, planner.cem.iterations=2]
  annealed_mppi: [planner.algorithm=annealed_mppi, planner.samples=10, planner.annealed.iterations=3]
