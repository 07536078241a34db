# MuJoCo's humanoid (21 torque motors) standing balance, read from where Debian's
# libmujoco-samples installs it (scripts/setup.sh installs the package); the standing pose is
# given here because that file has no keyframe. A 0.1 s lateral shove of 100 N (an impulse of
# 10 N s on 40.8 kg: 0.25 m/s) hits the torso at t = 1 s (run.push). docs/ROBOTS.md has what it
# achieves: not yet a stable stand (30 samples of 21 torques at 100 Hz).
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
  feet: [right_right_foot, left_right_foot, left_left_foot, right_left_foot]
planner:
  samples: 30
  horizon: 50
  dt: 0.01
  knots: 4
  interpolation: cubic
  # per motor in ctrl units (ctrl range [-1, 1]), about 8 N m of torque noise each: 8 N m / gear for
  # the abdomen, hips and knees (gear 40, 120, 80), twice that for the ankles (gear 20), arms 0.1.
  # One sigma for all motors (0.1) falls within 1.4 s without any shove.
  sigma: [0.2, 0.2, 0.2,  0.2, 0.2, 0.07, 0.1, 0.4, 0.4,  0.2, 0.2, 0.07, 0.1, 0.4, 0.4,
          0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
  lambda: 0.1
  weighting: normalized
  rate_hz: 100
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (30 samples take about 17 ms on 2 cores: docs/PERFORMANCE.md). Lock step ignores it.
  time_budget: 0.95
  seed: 42
task:
  stand_holds_yaw: true   # standing, keep the heading rather than turn toward a goal it cannot walk to
  costs:
    - {residual: base_position, norm: quadratic, weight: 1, scale: [100, 100, 3000]}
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
