# The Go2 (models/go2, from Unitree's published numbers) on the Go1's task below: same link lengths
# and standing pose, a 1.7 kg heavier trunk, stronger knees. Over DDS: wbmppi sim-robot/control
# --transport dds --profile unitree_go (docs/DEPLOY.md).
# Box push (paper eq. 4, SS IV-D): a free 3.5 kg, 0.36 m box 1 m ahead; push it 1 m forward.
# Walk cost + Q_box * L1 on the box's xy; the robot's goal is the box centre; success when the box comes
# within 0.3 m of its target. Then the box cost is dropped and the robot stands where it is.
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go2/box_push_planar_planner.xml   # the box planar (x, y, yaw; floor contact as
  plant: ../models/go2/box_push_plant.xml             # joint dry friction): docs/PERFORMANCE.md
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world, box]}   # every robot geom against the ground and the box
  planner_solver:         # planner fidelity trade (docs/PERFORMANCE.md, the fidelity ladder): PGS 5 with a
    solver: pgs           # dense Jacobian plans 21 % faster than CG 5 sparse (wall clock; it has only 4 %
    iterations: 5         # fewer instructions), 30/30 kept. Model file: Newton 4. No joint dry friction
    frictionloss: false   # (the plant keeps its 0.2 N m)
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
  box_target: [2.0, 0.0]
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 1.0}
    # Walk to a point 0.6 m behind the box on the push line, then into the box along that line.
    - {target: box, box_offset: 0.6, face: goal, position: [0, 0, 0.27], gait: trot, speed: 0.3, threshold: 0.15}
    - {target: box, face: push, position: [0, 0, 0.27], gait: trot, speed: 0.3, done_when: box, threshold: 0.3}
    - {target: hold, position: [0, 0, 0.27], gait: stand, box_weight: 0}
bridge:
  transport: dds   # Unitree's rt/lowstate and rt/lowcmd (bridge.dds.profile: unitree_go)
run:
  duration_s: 12.0
  success: box
  stop_on_success: true   # the paper stops a trial once the box is within 0.3 m
  box_radius: 0.3
