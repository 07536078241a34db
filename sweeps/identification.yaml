# The transfer table's third planner column (docs/ROBUSTNESS.md, docs/IDENTIFICATION.md): the
# nominal planner planning on the online identifier's estimate (identify.enabled: payload, gain
# scale, floor friction and actuation delay fitted while the robot moves; the planner model takes
# the identified values every 0.1 s and the identified delay drives the compensation). The same
# tasks, levels and seeds as sweeps/robustness.yaml, plus the three harder levels of
# sweeps/robustness_hard.yaml; synchronous, one thread per run, stopping on a fall.
configs:
  walk: ../configs/walk.yaml
  box_push_forward: ../configs/box_push_forward.yaml
  box_push_right: ../configs/box_push_right.yaml
  box_climb: ../configs/box_climb.yaml
seeds: 10
set: [run.stop_on_fall=true]
variants:
  identified_planner: [planner.robust.models=1, identify.enabled=true]
levels:
  nominal: []
  payload_1.5kg: [plant.perturb.payload_kg=1.5]
  kp_minus_15pct: [plant.perturb.kp_scale=0.85]
  floor_friction_0.4: [plant.perturb.floor_friction=0.4]
  actuation_delay_10ms: [plant.perturb.actuation_delay_s=0.01]
  actuation_delay_20ms: [plant.perturb.actuation_delay_s=0.02]
  ode_plant: [plant.engine=ode]
  estimator: [estimator.enabled=true]
  payload_3kg: [plant.perturb.payload_kg=3.0]
  kp_minus_30pct: [plant.perturb.kp_scale=0.7]
  floor_friction_0.3: [plant.perturb.floor_friction=0.3]
