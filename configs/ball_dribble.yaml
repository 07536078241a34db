# Ball dribble: a free 0.2 m, 0.4 kg ball 0.6 m ahead of the Go1 (models/go1/ball_world.xml);
# dribble it to a goal 2.5 m ahead. The walk cost with the object terms on the ball (task.box_body):
# Q * L1 on where the ball would come to rest if let go (its xy plus v|v|/2a, a its rolling
# deceleration: a kick that rolls it past the goal costs as much as one that falls short) against
# the goal, and its velocity against the commanded speed toward the goal. The robot walks to a point behind the ball, 0.13 m left of the
# line to the goal, so that the ball is in front of its right front foot (between the feet it would
# roll under the trunk, whose underside is 0.21 m up), then trots on past the ball, kicking it
# along; whenever it loses the ball it walks back behind it. Success is the task's own
# (run.predicates): the ball within 0.25 m of the goal at the end, and no fall. docs/TASKS.md has
# the results.
model:
  planner: ../models/go1/ball_planner.xml
  plant: ../models/go1/ball_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase)
    - {a: [subtree:trunk], b: [world, ball]}   # every robot geom against the ground and the ball
    - {a: [ball], b: [world]}                  # the ball on the ground
scene:
  objects:   # the ball's layout (the model file's own values; change them here for other layouts)
    - {name: ball, position: [0.6, 0.0], size: [0.2], mass: 0.4, friction: 0.5, rolling_friction: 0.02}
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
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (an iteration here takes longer than the period on 2 cores: docs/PERFORMANCE.md). Lock step
  # ignores it.
  time_budget: 0.95
  seed: 42
task:
  gait:
    stance_height: 0.2648
    cycle_s: 0.5
    duty: 0.7
    swing_height: 0.07     # the walk: 0.10; a lower swing kicks the ball less hard
  slowdown_distance: 0.05  # the push goal runs ahead of the ball: keep the speed up to it
  costs:
    - {residual: base_position, norm: l1, weight: 1, scale: [300, 300, 500]}
    - {residual: orientation, norm: quadratic, weight: 2.0e+5}
    - {residual: joint_position, norm: quadratic, weight: 750}
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: forward_velocity, norm: quadratic, weight: 1}
    - {residual: body_velocity, norm: quadratic, weight: 1.0e-4}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
    - {residual: box_rest_position, norm: l1, weight: 1, scale: [1000, 1000]}
    - {residual: box_velocity, norm: quadratic, weight: 30}
  object_deceleration: 1.4  # the ball rolling free: 5/7 mu_r g / r (models/go1/ball_world.xml)
  box_body: ball
  box_target: [2.5, 0.0]
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 1.0}
    # Walk to a point 0.5 m behind the ball on the line to the goal; then trot at a point 0.2 m
    # beyond the ball (kicking it along with the right front foot) until the ball has stayed within
    # 0.15 m of the goal for 0.5 s. Whenever the robot is less than 0.2 m behind the ball or more
    # than 0.2 m off its line, back to the approach point.
    - {target: box, box_offset: 0.5, box_lateral: 0.13, face: goal, position: [0, 0, 0.27], gait: trot, speed: 0.3, threshold: 0.1}
    - {target: box, box_offset: -0.2, box_lateral: 0.13, face: push, position: [0, 0, 0.27], gait: trot, speed: 0.25,
       done_when: box, threshold: 0.15, settle_s: 0.5, realign_distance: 0.2}
    - {target: hold, position: [0, 0, 0.27], gait: stand, box_weight: 0}
run:
  duration_s: 30.0
  success: predicates
  predicates:
    - {kind: within, body: ball, target: [2.5, 0.0], radius: 0.25, when: end}
    - {kind: no_fall}
