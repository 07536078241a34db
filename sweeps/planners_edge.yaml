# One level beyond sweeps/planners_hard.yaml, for MPPI and annealed MPPI only (predictive sampling
# and CEM already lose trials on the shipped climb and stairs), same 30-rollout budget, 5 seeds:
#   walk_faster:   the walk at 1.2 m/s (goal 1 m ahead, 6 s);
#   climb_taller:  a 0.34 m box, 1.26 times the Go1's standing height; goals and require_height
#                  raised by 0.10 m over box_climb.yaml;
#   stairs_steeper: 0.21 m risers (0.20 m treads), the top goal 0.24 m higher than stairs.yaml.
configs:
  walk_faster: {config: ../configs/walk.yaml, set: ['task.goals[1].speed=1.2']}
  climb_taller:
    config: ../configs/box_climb.yaml
    set: ['scene.box.size=[1.0, 0.8, 0.34]', 'task.goals[1].position=[1.1, 0, 0.61]',
          'task.goals[2].position=[1.1, 0, 0.61]', run.require_height=0.55]
  stairs_steeper:
    config: ../configs/stairs.yaml
    set: [scene.stairs.rise=0.21, 'task.goals[1].position=[2.1, 0, 1.11]',
          'task.goals[2].position=[2.1, 0, 1.11]']
seeds: 5
set: [run.stop_on_fall=true]
variants:
  mppi: [planner.algorithm=mppi]
  annealed_mppi: [planner.algorithm=annealed_mppi, planner.samples=10, planner.annealed.iterations=3]
