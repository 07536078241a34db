# The transfer table (docs/ROBUSTNESS.md): tasks x plant perturbations (levels) x planners
# (variants) x 10 seeds, synchronous, one thread per run, stopping on a fall.
# The randomised planner spreads its N 30 samples over 3 planner models (the nominal one and two
# drawn once from the ranges below, seed planner.robust.seed; sample n is rolled out in model
# n mod 3): the same 30 rollouts per control step as the nominal planner, so the two columns compare
# at equal compute. The perturbations apply to the plant only (plant.perturb), the planner keeps
# its nominal model (or models).
configs:
  walk: ../configs/walk.yaml
  box_push_forward: ../configs/box_push_forward.yaml
  box_push_right: ../configs/box_push_right.yaml
  box_climb: ../configs/box_climb.yaml
seeds: 10
set: [run.stop_on_fall=true]
variants:
  nominal_planner: [planner.robust.models=1]
  randomised_planner: [planner.robust.models=3, planner.robust.mode=spread,
                       'planner.robust.payload_kg=[0, 2]',
                       'planner.robust.kp_scale=[0.8, 1.0]', 'planner.robust.floor_friction=[0.4, 0.8]']
levels:
  nominal: []
  payload_1.5kg: [plant.perturb.payload_kg=1.5]
  kp_minus_15pct: [plant.perturb.kp_scale=0.85]
  floor_friction_0.4: [plant.perturb.floor_friction=0.4]
  actuation_delay_10ms: [plant.perturb.actuation_delay_s=0.01]
  actuation_delay_20ms: [plant.perturb.actuation_delay_s=0.02]
  ode_plant: [plant.engine=ode]
  estimator: [estimator.enabled=true]
