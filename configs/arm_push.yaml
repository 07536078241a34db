# A fixed-base six-joint arm (models/arm6/arm6.xml: UR5e's link lengths, masses and torque limits)
# pushes a 0.05 m, 0.1 kg block on its table 0.25 m sideways, from (0.45, -0.125) to
# (0.45, 0.125). The manipulation task kind: the block's horizontal distance to its target, and the
# arm's ball tip held at a push point 0.05 m behind the block on the line from the target through
# it, at the block's centre height; a posture and a joint-velocity regulariser. Success is the
# task's own (run.predicates): the block within 0.03 m of its target at the end. docs/TASKS.md has
# the results.
model:
  file: ../models/arm6/arm6.xml
  keyframe: home
scene:
  objects:   # the block's layout (the model file's own values; change them here for other layouts)
    - {name: block, position: [0.45, -0.125], size: [0.05, 0.05, 0.05], mass: 0.1, friction: 0.5}
planner:
  samples: 30
  horizon: 50
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.1]              # every joint target [rad]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  seed: 42
task:
  kind: manipulation
  manipulation:
    effector: tip
    object: block
    target: [0.45, 0.125]
    standoff: 0.05          # the block's half size 0.025 + the tip's radius 0.02 + 5 mm
    threshold: 0.03
    costs:
      - {residual: object_position, norm: smooth_l1, delta: 0.005, weight: 1000}
      - {residual: push_point, norm: quadratic, weight: 1000}
      - {residual: posture, norm: quadratic, weight: 1}
      - {residual: joint_velocity, norm: quadratic, weight: 0.1}
run:
  duration_s: 6.0
  success: predicates
  predicates:
    - {kind: within, body: block, target: [0.45, 0.125], radius: 0.03, when: end}
