# The paper's octagon loop at 0.2 m/s: (1,0) (2,1) (2,2) (1,3) (0,3) (-1,2) (-1,1) (0,0), then stand.
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go1/flat_planner.xml
  plant: ../models/go1/flat_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world]}   # every robot geom against the ground
  planner_solver:         # planner fidelity trade for real time (docs/PERFORMANCE.md): Newton 3 without joint dry
    iterations: 3         # friction, 10/10 seeds at +1.5 % time to goal and +3.2 % closed-loop cost against the
    frictionloss: false   # model file's Newton 4 (the plant keeps its 0.2 N m)
planner:
  samples: 30
  horizon: 40
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.06, 0.2, 0.2]   # hip, thigh, calf [rad]
  lambda: 0.1
  weighting: normalized     # the paper code's min-max normalised eq. 1
  rate_hz: 100
  seed: 42
task:
  gait:
    stance_height: 0.2648  # foot depth below the thigh joint in stance [m]; leg lengths and home come from the model
    cycle_s: 0.5
    duty: 0.7
    swing_height: 0.10
  costs:
    - {residual: base_position, norm: l1, weight: 1, scale: [300, 300, 500]}
    - {residual: orientation, norm: quadratic, weight: 2.0e+5}
    - {residual: joint_position, norm: quadratic, weight: 750}
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: forward_velocity, norm: quadratic, weight: 1}
    - {residual: body_velocity, norm: quadratic, weight: 1.0e-4}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 0.3}
    - {position: [1, 0, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [2, 1, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [2, 2, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [1, 3, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [0, 3, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [-1, 2, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [-1, 1, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [0, 0, 0.27], gait: trot, speed: 0.2, threshold: 0.2}
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2}
run:
  duration_s: 60.0
  success: all_phases     # every waypoint reached within its 0.2 m threshold, in order, no fall
  stop_on_success: true
