# Climb a staircase of 4 steps (0.15 m rise, 0.20 m run) to its landing and stand there.
# Every field not given here keeps its default; the resolved config is saved with each run.
model:
  planner: ../models/go1/stairs_planner.xml
  plant: ../models/go1/stairs_plant.xml
  keyframe: home
  planner_contacts:       # the planner's only contacts (predefined pairs, no broad phase): docs/PERFORMANCE.md
    - {a: [subtree:trunk], b: [world]}   # every robot geom against the ground and the steps
  planner_solver:         # planner fidelity trade (docs/PERFORMANCE.md): -21 % instructions, 10/10 kept
    frictionloss: false   # no joint dry friction in the planner model (the plant keeps its 0.2 N m)
scene:
  stairs: {rise: 0.15, run: 0.20, start_x: 0.8, width: 1.2, landing: 1.0}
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
    cycle_s: 0.74           # the slower trot with a high swing, as for the box climb
    duty: 0.7
    swing_height: 0.20
    terrain_aware: true     # stance depth follows the step under (and 0.2 m ahead of) each leg
    terrain_lookahead: 0.2  # one tread
    level_feet: true        # legs along gravity, not along the pitched trunk
  pitch_reference: terrain  # trunk pitch follows the slope under the legs (0.64 rad on these stairs)
  max_pitch: 0.6            # just under the stairs' mean slope (0.64 rad): the slope under the thighs
                            # reaches 0.67 rad just after the front pair steps up
  costs:
    - {residual: base_position, norm: l1, weight: 1, scale: [600, 300, 1000]}
    - {residual: orientation, norm: quadratic, weight: 2.0e+5}
    - {residual: joint_position, norm: quadratic, weight: 300}  # looser gait tracking: legs fold onto the treads
    - {residual: joint_velocity, norm: quadratic, weight: 0.1}
    - {residual: forward_velocity, norm: quadratic, weight: 1}
    - {residual: body_velocity, norm: quadratic, weight: 1.0e-4}
    - {residual: effort, norm: quadratic, weight: 1.0e-3}
  goals:
    - {position: [0, 0, 0.27], gait: stand, threshold: 0.2, dwell_s: 0.3}
    - {position: [2.1, 0, 0.87], gait: trot, speed: 0.3, threshold: 0.05}
    - {position: [2.1, 0, 0.87], gait: stand, threshold: 0.2}
run:
  duration_s: 14.0
  success: final_goal
  require_height: 0.8    # trunk near the landing's standing height (0.6 m landing + 0.27 m)
