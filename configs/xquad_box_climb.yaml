# XQuad (models/xquad) climbs onto a static box as high as the Go1's (0.24 m; 1.2 m square, the Go1's
# 1.0 x 0.8 m box widened for the larger robot), stands on
# top, walks off the far side and stands: configs/box_climb.yaml's task on a second robot, from one
# MJCF and this file (docs/ROBOTS.md). Terrain-aware, gravity-aligned legs as the Go1's climb.
model:
  file: ../models/xquad/box_climb.xml
  keyframe: home
  planner_contacts:
    - {a: [subtree:base], b: [world, box]}   # every robot geom against the ground and the box
  planner_solver:         # the Go1's planner physics (configs/walk_one_model.yaml)
    timestep: 0.01
    cone: pyramidal
    solver: newton
    iterations: 4
    tolerance: 1.0e-6
  plant_solver:
    timestep: 0.002
    cone: elliptic
    impratio: 10
    solver: newton
    iterations: 50
    tolerance: 1.0e-10
scene:
  box: {size: [1.2, 1.2, 0.24], position: [1.6, 0.0], yaw: 0.0, robot_friction: 0.8}
planner:
  samples: 30
  horizon: 40
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.06, 0.2, 0.2]   # HAA, HFE, KFE [rad]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (an iteration here takes longer than the period on 2 cores: docs/PERFORMANCE.md). Lock step
  # ignores it.
  time_budget: 0.95
  seed: 42
task:
  stand_holds_yaw: true   # standing, keep the heading rather than turn toward a goal it cannot walk to
  gait:
    cycle_s: 0.74
    duty: 0.7
    swing_height: 0.25
    terrain_aware: true
    terrain_lookahead: 0.35
    level_feet: true
  costs:
    - {residual: base_position, norm: l1, weight: 1, scale: [600, 300, 1000]}
    - {residual: orientation, norm: quadratic, weight: 5.0e+4}
    - {residual: joint_position, norm: quadratic, weight: 300}
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: forward_velocity, norm: quadratic, weight: 100}  # as configs/xquad_walk.yaml
    - {residual: body_velocity, norm: quadratic, weight: 10}      # as configs/xquad_walk.yaml
    - {residual: effort, norm: quadratic, weight: 1.0e-4}
  goals:
    - {position: [0, 0, 0.58], gait: stand, threshold: 0.2, dwell_s: 0.3}
    - {position: [1.6, 0, 0.82], gait: trot, speed: 0.3, threshold: 0.15}          # on top
    - {position: [1.6, 0, 0.82], gait: stand, threshold: 0.2, dwell_s: 1.0}
    - {position: [3.2, 0, 0.58], gait: trot, speed: 0.3, threshold: 0.1}           # off the far side
    - {position: [3.2, 0, 0.58], gait: stand, threshold: 0.2}
run:
  duration_s: 20.0
  success: final_goal
  fall_height: 0.3
  require_height: 0.75   # trunk above 0.75 m at some time: it stood on the 0.24 m box
