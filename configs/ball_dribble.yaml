# Ball dribble: a free 0.2 m, 0.4 kg ball 0.6 m ahead of the Go1 (models/go1/ball_world.xml);
# dribble it to a goal 2.5 m ahead. The walk cost with the object terms on the ball (task.box_body):
# Q * L1 on the ball's xy against the goal and the push-line alignment; the robot walks behind the
# ball on the line to the goal, then trots into it. Success is the task's own (run.predicates): the
# ball within 0.25 m of the goal at the end, and no fall. docs/TASKS.md has the results.
model:
  planner: ../models/go1/ball_planner.xml
  plant: ../models/go1/ball_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase)
    - {a: [subtree:trunk], b: [world, ball]}   # every robot geom against the ground and the ball
    - {a: [ball], b: [world]}                  # the ball on the ground
planner:
  samples: 30
  horizon: 40
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.06, 0.2, 0.2]   # hip, thigh, calf [rad]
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
    - {residual: box_position, norm: l1, weight: 1, scale: [1000, 1000]}
    - {residual: push_alignment, norm: l1, weight: 300}
  box_body: ball
  box_target: [2.5, 0.0]
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 1.0}
    # Walk to a point 0.5 m behind the ball on the line to the goal, then into the ball along it.
    - {target: box, box_offset: 0.5, face: goal, position: [0, 0, 0.27], gait: trot, speed: 0.3, threshold: 0.15}
    - {target: box, box_offset: 0.2, face: push, position: [0, 0, 0.27], gait: trot, speed: 0.2, done_when: box, threshold: 0.15}
    - {target: hold, position: [0, 0, 0.27], gait: stand, box_weight: 0}
run:
  duration_s: 15.0
  success: predicates
  predicates:
    - {kind: within, body: ball, target: [2.5, 0.0], radius: 0.25, when: end}
    - {kind: no_fall}
