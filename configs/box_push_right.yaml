# Box push (paper eq. 4, SS IV-D): a free 3.5 kg, 0.36 m box 1 m ahead; push it 1 m forward and 0.75 m right.
# Walk cost + Q_box * L1 on the box's xy; the robot's goal is the box centre; success when the box comes
# within 0.3 m of its target. Then the box cost is dropped and the robot stands where it is.
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go1/box_push_planner.xml
  plant: ../models/go1/box_push_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world, box]}   # every robot geom against the ground and the box; box-floor is the scene's own pair
  planner_solver:         # planner fidelity trade (docs/PERFORMANCE.md, the fidelity ladder): PGS 5 with a
    solver: pgs           # dense Jacobian plans 19 % faster than Newton 3 sparse (wall clock), 29/30 as
    iterations: 5         # Newton 3 over seeds 1-30. Model file: Newton 4. No joint dry friction (the
    frictionloss: false   # plant keeps its 0.2 N m)
    jacobian: dense
scene:
  box: {size: [0.36, 0.36, 0.36], mass: 3.5, position: [1.0, 0.0], yaw: 0.0,
       friction: 0.8, robot_friction: 0.1}  # box-floor 0.8 (what it was under the larger-of rule)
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
    - {residual: box_position, norm: l1, weight: 1, scale: [1000, 1000]}
    - {residual: push_alignment, norm: l1, weight: 300}
  box_target: [2.0, -0.75]
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 1.0}
    # Walk to a point 0.6 m behind the box on the push line, then into the box along that line.
    # Whenever the root is less than 0.35 m behind the box's centre along the push line, or more
    # than 0.35 m off that line (the box turned and slid off the robot's side), back to the
    # approach point: pushing on from there walks past the box instead of behind it.
    - {target: box, box_offset: 0.6, face: goal, position: [0, 0, 0.27], gait: trot, speed: 0.3, threshold: 0.15}
    - {target: box, face: push, position: [0, 0, 0.27], gait: trot, speed: 0.3, done_when: box, threshold: 0.3,
       realign_distance: 0.35}
    - {target: hold, position: [0, 0, 0.27], gait: stand, box_weight: 0}
run:
  duration_s: 12.0
  success: box
  stop_on_success: true   # the paper stops a trial once the box is within 0.3 m
  box_radius: 0.3
