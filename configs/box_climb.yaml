# Box climb (paper SS IV-C): onto a static box of the robot's own height (0.24 m), stand on top, walk off
# the far side and stand. No contact schedule: the trot reference and the pose goals are all there is.
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go1/box_climb_planner.xml
  plant: ../models/go1/box_climb_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world, box]}   # every robot geom against the ground and the box
scene:
  box: {size: [1.0, 0.8, 0.24], position: [1.1, 0.0], yaw: 0.0, robot_friction: 0.8}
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
  # Real time: the rollouts get 95 % of the 10 ms period; one that would end later is not started
  # (an iteration here takes longer than the period on 2 cores: docs/PERFORMANCE.md). Lock step
  # ignores it.
  time_budget: 0.95
  seed: 42
task:
  gait:
    stance_height: 0.2648  # foot depth below the thigh joint in stance [m]; leg lengths and home come from the model
    cycle_s: 0.74         # the paper code's slower trot, with a high swing for the 0.24 m step
    duty: 0.7
    swing_height: 0.20
    terrain_aware: true     # stance depth follows the ground under each leg (box top vs floor)
    terrain_lookahead: 0.3  # probe 0.3 m ahead so a leg approaching the box already reaches up
    level_feet: true        # legs along gravity while the trunk pitches up onto the box
  costs:
    - {residual: base_position, norm: l1, weight: 1, scale: [600, 300, 1000]}
    - {residual: orientation, norm: quadratic, weight: 5.0e+4}  # a quarter of the walk's: the trunk may pitch while the legs step up
    - {residual: joint_position, norm: quadratic, weight: 300}  # looser gait tracking: legs must fold onto the box
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: forward_velocity, norm: quadratic, weight: 1}
    - {residual: body_velocity, norm: quadratic, weight: 1.0e-4}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 0.3}
    - {position: [1.1, 0, 0.51], gait: trot, speed: 0.3, threshold: 0.15}          # on top
    - {position: [1.1, 0, 0.51], gait: stand, threshold: 0.2, dwell_s: 1.0}
    - {position: [2.3, 0, 0.27], gait: trot, speed: 0.3, threshold: 0.1}           # off the far side
    - {position: [2.3, 0, 0.27], gait: stand, threshold: 0.2}
bridge:
  safety:
    # Stepping onto a box of its own height pitches the trunk by about asin(0.24 / 0.38) = 0.68 rad
    # (hips 0.38 m apart); 0.62 rad measured in the synchronous climb. The default 0.5 would damp the
    # climb halfway; 0.9 rad still catches a fall over.
    tilt_max_rad: 0.9
run:
  duration_s: 18.0
  success: final_goal
  require_height: 0.45   # trunk above 0.45 m at some time: it stood on the 0.24 m box
