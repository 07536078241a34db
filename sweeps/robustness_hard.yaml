# Three harder levels of the transfer table (docs/ROBUSTNESS.md) for the nominal and randomised
# planners of sweeps/robustness.yaml: payload +3 kg (a fifth of the Go1's mass), kp -30 %, floor
# friction 0.3. The identified planner's column at the same levels is sweeps/identification.yaml.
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
  payload_3kg: [plant.perturb.payload_kg=3.0]
  kp_minus_30pct: [plant.perturb.kp_scale=0.7]
  floor_friction_0.3: [plant.perturb.floor_friction=0.3]
