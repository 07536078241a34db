# Delay compensation in lock step (docs/ROBUSTNESS.md): a 20 ms actuation delay in the plant, the
# planner planning from the measured state (off) or from the state predicted 20 ms ahead with its
# commands sent 20 ms early (on), synchronous, one thread per run, seeds 1-10. The "off" runs are
# the transfer table's actuation_delay_20ms cells for the nominal planner, run again.
configs:
  walk: ../configs/walk.yaml
  box_push_forward: ../configs/box_push_forward.yaml
seeds: 10
set: [run.stop_on_fall=true, plant.perturb.actuation_delay_s=0.02]
variants:
  compensation_off: [planner.compensation.enabled=false]
  compensation_on: [planner.compensation.enabled=true, planner.compensation.actuation_delay_s=0.02]
