# The paper's α diagnostics on Door/UR5e (issue 12): QAvatar with the good source, with the weak
# source (20 000-step Panda model, shipped as sources/door_panda_weak) and the identity mapping
# (a negative-transfer case), 100 000 steps, seed 0.
#   qavatar experiment --config config/experiments/alpha_diagnostics_door.yaml
experiment:
  out: runs/experiment_alpha_door
  jobs: 2
  steps: 100000
  runs:
  - {task: door, config: config/transfer_door_ur5e_cpu.yaml,
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, identity_mapping],
     seeds: [0]}
  - {task: door, config: config/transfer_door_ur5e_cpu.yaml, name: weak,
     source: src/qavatar_bringup/sources/door_panda_weak, methods: [qavatar], seeds: [0]}
