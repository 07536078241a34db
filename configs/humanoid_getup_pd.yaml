# MuJoCo's humanoid gets up from lying on its back (keyframe 'lying') or, with
# --set model.keyframe=prone, on its front, and stands: configs/humanoid_stand_pd.yaml's robot (its
# servos at the former, half gains) and costs with 30 samples at twice the noise (sigma 0.2: 14/15
# from the back, 10/10 from the front; at 0.1, 5/10 from the back). No contact schedule or motion
# reference: the stand costs are all there is. Falls are not checked, as it starts on the floor.
# Success is the torso above 1.1 m at some time and within 0.3 m of the origin at the end.
# docs/ROBOTS.md.
model:
  file: /usr/share/mujoco/model/humanoid/humanoid.xml
  keyframe: lying
  keyframes:
    # every joint at 0 (its spring's rest angle); torso 1.285 m up puts the feet on the floor
    - name: stand
      qpos: [0, 0, 1.285, 1, 0, 0, 0,
             0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0]
    # on its back: the torso 0.12 m up, turned 90 degrees about y, every joint at 0
    - name: lying
      qpos: [0, 0, 0.12, 0.7071068, 0, -0.7071068, 0,
             0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0,   0, 0, 0, 0, 0, 0]
    # on its front: the torso 0.12 m up, turned 90 degrees about y the other way (face down)
    - name: prone
      qpos: [0, 0, 0.12, 0.7071068, 0, 0.7071068, 0,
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
  samples: 30
  horizon: 50
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.2]              # every joint target [rad]; the stand's 0.1 gets up 5/10
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (30 samples take about 15 ms on 2 cores, so about 36 % are not run: docs/ROBOTS.md). Lock
  # step ignores it.
  time_budget: 0.95
  seed: 42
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
  goals:
    - {position: [0, 0, 1.285], gait: stand, threshold: 0.3}
run:
  duration_s: 8.0
  success_radius: 0.3      # the torso within 0.3 m of the origin at the end
  require_height: 1.1      # and above 1.1 m at some time (standing 1.285 m)
  fall_height: -1          # no fall check: it starts on the floor
  min_upright: -1
