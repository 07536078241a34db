# An oracle planner beside the transfer table's three (docs/ROBUSTNESS.md): the nominal planner
# planning on the plant's true perturbation from the first step. Two rollout models, both the
# perturbed one (planner.robust: include_nominal false, each range a single value, samples spread
# over the two: the same 30 rollouts as one model); for the delay, the compensation with the known
# delay. It bounds what planning on identified values can give: the identified planner
# (sweeps/identification.yaml) at best plans on the truth. The cells where the identified planner
# fell short of the better of the other two; synchronous, one thread per run, stopping on a fall.
configs:
  box_push_right: ../configs/box_push_right.yaml
  box_climb: ../configs/box_climb.yaml
seeds: 10
set: [run.stop_on_fall=true]
variants:
  oracle_planner: [planner.robust.models=2, planner.robust.mode=spread, planner.robust.include_nominal=false]
levels:
  payload_1.5kg: [plant.perturb.payload_kg=1.5, 'planner.robust.payload_kg=[1.5, 1.5]']
  payload_3kg: [plant.perturb.payload_kg=3.0, 'planner.robust.payload_kg=[3.0, 3.0]']
  kp_minus_15pct: [plant.perturb.kp_scale=0.85, 'planner.robust.kp_scale=[0.85, 0.85]']
  actuation_delay_20ms: [plant.perturb.actuation_delay_s=0.02, planner.compensation.enabled=true, planner.compensation.actuation_delay_s=0.02]
