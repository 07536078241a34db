# Walk 3 m over uneven ground: a height field of smooth random bumps (scene.terrain).
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go1/rough_planner.xml
  plant: ../models/go1/rough_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world]}   # every robot geom against the ground and the terrain
  # One contact per foot with the terrain's surface, not MuJoCo's one per grid prism it touches (six
  # or seven on this 2.5 cm grid), and no joint dry friction (the plant keeps both of MuJoCo's):
  # 36.6 -> 9.9 ms per iteration on a run's states, 10/10 kept (docs/PERFORMANCE.md).
  planner_hfield_contact: surface
  planner_solver:
    frictionloss: false
scene:
  terrain: {roughness: 0.05, bump_size: 0.25, flat_radius: 0.45, seed: 1}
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
    - {position: [3.0, 0, 0.30], gait: trot, speed: 0.4, threshold: 0.05}
    - {position: [3.0, 0, 0.30], gait: stand, threshold: 0.2}
run:
  duration_s: 12.0
  success: final_goal
