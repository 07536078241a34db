# MuJoCo's humanoid, standing behind joint PD servos (configs/humanoid_stand_pd.yaml's, at half its gains),
# brings its right hand to a point 0.4 m in front of the chest (the torso's origin at its standing
# height) and holds it there. Success is the task's own (run.predicates): the hand within 0.05 m
# of the point for 1 s without a break, and no fall. docs/TASKS.md has the results.
model:
  file: /usr/share/mujoco/model/humanoid/humanoid.xml
  keyframe: stand
  keyframes:
    # every joint at 0 (its spring's rest angle); torso 1.285 m up puts the feet on the floor
    - name: stand
      qpos: [0, 0, 1.285, 1, 0, 0, 0,
             0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0]
  planner_contacts:
    - {a: [subtree:torso], b: [world]}   # the robot against the floor only
  planner_solver:
    iterations: 4
robot:
  root_body: torso
  motor_pd:   # joint torque = kp (target - angle) - kd rate, within each motor's gear x [-1, 1] N m
    # kp twice each motor's gear (hips y 240 N m/rad, knees 160, abdomen and hips x z 80, ankles
    # and shoulders 40), kd kp/50
    kp_per_gear: 2
    kd_per_kp: 0.02
  feet: [right_right_foot, left_right_foot, left_left_foot, right_left_foot]
planner:
  # configs/humanoid_stand_pd.yaml's former real-time planner: 16 samples at sigma 0.07 fit the
  # 10 ms period on 2 cores; synchronous 10/10 as the 30 at 0.1, docs/TASKS.md
  samples: 16
  horizon: 50
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.07]             # every joint target [rad]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  seed: 42
  compensation: {enabled: true}   # real time: plan from the state the latency ahead
task:
  stand_holds_yaw: true   # standing, keep the heading rather than turn toward a goal it cannot walk to
  costs:
    - {residual: base_position, norm: quadratic, weight: 1, scale: [1000, 1000, 3000]}   # 100: 6/10 drift past 0.3 m after the shove
    - {residual: upright, norm: quadratic, weight: 3000}
    - {residual: com_over_feet, norm: quadratic, weight: 3000}
    - {residual: posture, norm: quadratic, weight: 10}
    - {residual: body_velocity, norm: quadratic, weight: 5}
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
    - {residual: body_position, body: right_hand, target: [0.4, 0, 1.285], norm: quadratic, weight: 3000}
  goals:
    - {position: [0, 0, 1.285], gait: stand, threshold: 0.3}
run:
  duration_s: 4.0
  fall_height: 0.9         # fallen: torso below 0.9 m (standing 1.285 m)
  min_upright: 0.7
  success: predicates
  predicates:
    - {kind: within, body: right_hand, target: [0.4, 0, 1.285], radius: 0.05, when: hold, hold_s: 1.0}
    - {kind: no_fall}
