# The paper's α diagnostics on Door/UR5e (issue 12): QAvatar with the weak source (20 000-step
# Panda model, shipped as sources/door_panda_weak) and with the identity mapping (a
# negative-transfer case), 100 000 steps, seed 0. The good-source run they are plotted against is
# the main grid's door_qavatar_s0 (config/experiments/ur5e_transfer.yaml: the same config, seed
# and source; the runs are deterministic, so running it again here would repeat it step for step).
#   qavatar experiment --config config/experiments/alpha_diagnostics_door.yaml
#   qavatar report runs/experiment_ur5e/door_qavatar_s0 runs/experiment_alpha_door/* --out DIR
experiment:
  out: runs/experiment_alpha_door
  jobs: 2
  steps: 100000
  runs:
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [identity_mapping], seeds: [0]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml], name: weak,
     source: src/qavatar_bringup/sources/door_panda_weak, methods: [qavatar], seeds: [0]}
