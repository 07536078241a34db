# configs/walk.yaml with the online identifier beside the loop (docs/IDENTIFICATION.md): payload, gain
# scale, floor friction and actuation delay fitted while the robot walks, the planner planning on what
# was identified. Try it against a plant that differs from the model:
#   wbmppi run configs/walk_identified.yaml --set plant.perturb.payload_kg=1.5
model:
  planner: ../models/go1/flat_planner.xml
  plant: ../models/go1/flat_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world]}   # every robot geom against the ground
  planner_solver:         # planner fidelity trade, measured in docs/PERFORMANCE.md (the fidelity ladder)
    solver: cg            # 4 conjugate-gradient iterations: 172 M instructions per iteration against
    iterations: 4         # Newton 3's 194 M, walk 10/10 either way (model file: Newton, 4 iterations)
    frictionloss: false   # no joint dry friction in the planner model (the plant keeps its 0.2 N m)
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
    - {position: [1, 0, 0.27], gait: trot, speed: 0.4, threshold: 0.05}
    - {position: [1, 0, 0.27], gait: stand, threshold: 0.2}
run:
  duration_s: 6.0
  success_radius: 0.1
identify:
  enabled: true
