# The paper's UR5e comparison on task version 3 (issue 21): Door and Wipe, QAvatar (cpu-profile
# flows), SAC from scratch and fine-tuning, five seeds, 100 000 target steps, in-process, the
# paper's evaluation (5 deterministic episodes every 2 000 steps) and a snapshot every 10 000
# steps for scripts/evaluate-snapshots (20 episodes). Two runs at a time, one thread each (one
# per core on the 2-core machine), from one frozen build. Seed-major: every finished seed is a
# comparison. Plan and progress: docs/results/README.md.
#   qavatar experiment --config config/experiments/ur5e_v3.yaml [--only 'door_sac_s0,door_ft_s0']
# Resumable: the same command continues an interrupted run from its checkpoint (20 000 steps).
experiment:
  out: runs/experiment_ur5e_v3
  jobs: 2
  steps: 100000
  runs:
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [0]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [0]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [1]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [1]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [2]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [2]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [3]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [3]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [4]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [4]}
