# MuJoCo's humanoid standing balance as configs/humanoid_stand.yaml, with a joint PD servo in front
# of each of its 21 torque motors (robot.motor_pd, limited to the motor's own torque): the planner
# samples joint targets, as for the Go1, instead of raw torques. A 0.1 s lateral shove of 100 N
# (10 N s on 40.8 kg: 0.25 m/s) hits the torso at t = 1 s. docs/ROBOTS.md has the results.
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
    # kp four times each motor's gear (hips y 480 N m/rad, knees 320, abdomen and hips x z 160,
    # ankles and shoulders 80), kd kp/50, as the walk's (docs/ROBOTS.md): with 30 samples at sigma
    # 0.1, the 200 N shove 18/20; the former 16 at sigma 0.07 with half these gains took 6/10
    kp_per_gear: 4
    kd_per_kp: 0.02
  feet: [right_right_foot, left_right_foot, left_left_foot, right_left_foot]
planner:
  # 0.8 s ahead, 18 samples: the same physics steps per iteration as 30 samples of 0.5 s. The
  # longer plan sees a fall coming in time to step: with sigma 0.15 below, seeds 1-20 at 200 N to
  # the left 20/20, to the right 20/20, forward 100 N 19/20, where 30 samples 0.5 s ahead at sigma
  # 0.1 made 18/20, 16/20 and 10/20. docs/ROBOTS.md has the runs
  samples: 18
  horizon: 80
  dt: 0.01
  knots: 4
  interpolation: cubic
  # Every joint target [rad]. 0.15 finds the step a 200 N forward shove needs: seeds 1-20 17/20,
  # where 0.1 made 7/20; 0.2 drifts more standing, up to 0.29 m off after 100 N forward
  sigma: [0.15]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  # Real time: the rollouts get 95 % of the 10 ms period and one that would end later is not
  # started (18 samples take about 15 ms on 2 cores, so about 11 run), as in humanoid_walk.yaml.
  # Lock step ignores it and runs all 18
  time_budget: 0.95
  seed: 42
  # Real time: plan from the state predicted the measured latency ahead (5-9 ms). Lock step has no
  # latency, so synchronous runs are unchanged.
  compensation: {enabled: true}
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
  duration_s: 4.0
  success_radius: 0.3      # the torso within 0.3 m of where it stood, at the end
  fall_height: 0.9         # fallen: torso below 0.9 m (standing 1.285 m)
  min_upright: 0.7
  push: {enabled: true, start_s: 1.0, duration_s: 0.1, force: [0, 100, 0]}
