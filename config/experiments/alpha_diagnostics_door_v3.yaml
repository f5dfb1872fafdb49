# The paper's α diagnostics on task version 3, Door/UR5e (issue 21): QAvatar with the weak
# source (the Door run's 100 000-step Panda model, sources/door_panda_weak) and with the identity mapping
# (a negative-transfer case), `cpu` profile, 100 000 steps, seed 0, the grid's evaluation and
# snapshots. The good-source run they are read against is the grid's door_qavatar_s0
# (config/experiments/ur5e_v3.yaml: the same configs, seed and source).
#   qavatar experiment --config config/experiments/alpha_diagnostics_door_v3.yaml
#   qavatar report runs/experiment_ur5e_v3/door_qavatar_s0 runs/experiment_alpha_door_v3/* \
#       --baselines docs/results/baselines_task_v3.jsonl --out DIR
experiment:
  out: runs/experiment_alpha_door_v3
  jobs: 2
  steps: 100000
  runs:
  - {task: door, methods: [identity_mapping], seeds: [0],
     config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda}
  - {task: door, name: weak, methods: [qavatar], seeds: [0],
     config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda_weak}
