# configs/walk.yaml with one MJCF for planner and plant (models/go1/flat.xml, no <option>): the two
# models' physics come from planner_solver and plant_solver instead of two model files. Runs the same
# log as configs/walk.yaml (tests/simulated_plant_test.cc checks it).
model:
  file: ../models/go1/flat.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world]}   # every robot geom against the ground
  planner_solver:       # models/go1/planner_options.xml, then walk.yaml's fidelity trade
    cone: pyramidal
    solver: cg
    iterations: 4
    tolerance: 1.0e-6
    frictionloss: false
  plant_solver:         # models/go1/plant_options.xml
    timestep: 0.002
    cone: elliptic
    impratio: 10
    solver: newton
    iterations: 50
    tolerance: 1.0e-10
planner:
  samples: 30
  horizon: 40
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.06, 0.2, 0.2]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  seed: 42
task:
  gait:
    stance_height: 0.2648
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
    - {position: [1, 0, 0.27], gait: trot, speed: 0.4, threshold: 0.05}
    - {position: [1, 0, 0.27], gait: stand, threshold: 0.2}
run:
  duration_s: 6.0
  success_radius: 0.1
