# MuJoCo's humanoid behind joint PD servos (configs/humanoid_walk.yaml's model, servos, gait and
# terms) turns 90 degrees left on the spot, walks 0.5 m forward in its new heading to (0, 0.5) and
# stands: a stand, a stepping phase that holds its spot with the heading 90 degrees (reached within
# 10 degrees of it and 0.3 m of the spot; task goals' face: heading, docs/TASKS.md), a walk at
# 0.25 m/s, stepping on the spot for 1.5 s, a stand. Success: the turn reached, the torso within
# 0.2 m of (0, 0.5) at 12 s, no fall. docs/ROBOTS.md has the results.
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
    # ankles and shoulders 80), kd kp/50: twice the former gains. At those a stance knee sagged
    # 0.1-0.27 rad under its load, every other step, faster than the plan's offsets can follow.
    # With these the turn and walk succeed 17/20 with 1 fall against 14/20 with 4. docs/ROBOTS.md
    # has the runs
    kp_per_gear: 4
    kd_per_kp: 0.02
  feet: [right_right_foot, left_right_foot, left_left_foot, right_left_foot]
planner:
  samples: 30
  horizon: 50
  dt: 0.01
  knots: 4
  interpolation: cubic
  sigma: [0.1]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (30 samples take about 16 ms on 2 cores, so about 43 % are not run: docs/ROBOTS.md). Lock
  # step ignores it.
  time_budget: 0.95
  seed: 42
  compensation: {enabled: true}
  feedforward: true        # the knots are offsets from the gait's joint targets (docs/PLANNERS.md)
task:
  stand_holds_yaw: true
  # Hold the heading inside 0.4 m of the goal: at the default 0.1 the humanoid, a step past its
  # goal, turned around to face it (yaw 30 -> 180 degrees in 1.5 s) and walked off in the stand.
  face_goal_distance: 0.4
  gait:
    cycle_s: 0.8
    duty: 0.6
    swing_height: 0.05
    stance_height: 0.66
    phase_offsets: [0, 0, 0.5, 0.5]
  costs:
    - {residual: base_position, norm: quadratic, weight: 1, scale: [30, 30, 3000]}   # weak in x, y: no lunge at the goal
    - {residual: orientation, norm: quadratic, weight: 3.0e+4}
    - {residual: capture_point, norm: quadratic, weight: 3000}     # with the lead of the commanded speed
    - {residual: joint_position, norm: quadratic, weight: 100}
    - {residual: forward_velocity, norm: quadratic, weight: 300}   # 100: lunges at 0.6-0.8 m/s, 2 falls in 10
    - {residual: body_velocity, norm: quadratic, weight: 5}
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
    # Only in the turn on the spot, the stepping and the stand at the goal (phases [1, 3, 4]): hold
    # the spot as humanoid_stand_pd.yaml does, where the walk's weak x, y must not pull
    - {residual: base_position, norm: quadratic, weight: 1, scale: [1000, 1000, 0], phases: [1, 3, 4]}
    - {residual: com_over_feet, norm: quadratic, weight: 3000, phases: [1, 3, 4]}
  goals:
    - {position: [0, 0, 1.285], gait: stand, threshold: 0.3, dwell_s: 0.5}
    # the turn: stepping on the spot, the yaw reference 90 degrees left
    - {position: [0, 0, 1.285], target: hold, gait: trot, speed: 0, face: heading, heading: 90,
       heading_threshold: 10, threshold: 0.3, dwell_s: 0.5}
    - {position: [0, 0.5, 1.285], gait: trot, speed: 0.25, threshold: 0.2}   # as humanoid_walk.yaml
    - {position: [0, 0.5, 1.285], gait: trot, speed: 0, threshold: 0.3, dwell_s: 1.5}
    - {position: [0, 0.5, 1.285], gait: stand, threshold: 0.3}
run:
  duration_s: 12.0
  success: predicates
  predicates:
    - {kind: phase_reached, phase: 2}   # the turn done: within 10 degrees of 90, near the spot
    - {kind: within, body: torso, target: [0, 0.5], radius: 0.2}
    - {kind: no_fall}
  fall_height: 0.9
  min_upright: 0.7
