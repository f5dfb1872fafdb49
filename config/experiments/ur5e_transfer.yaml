# The paper's UR5e comparison (issue 12): Door and Wipe, QAvatar (cpu-profile flows), SAC from
# scratch and fine-tuning, 3 seeds, 100 000 target steps, in-process; plus one Door QAvatar
# seed through the launched node graph, and one Door QAvatar seed with the paper's flow profile
# (6 couplings of 256-wide nets, alpha from 1e5 samples; about half the cpu profile's speed).
# Two runs at a time (one per core on the 2-core machine).
#   qavatar experiment --config config/experiments/ur5e_transfer.yaml
# Resumable: run the same command again after an interruption.
# A part of it (one seed here, another on a second machine): add --only '*_s2' (run-name patterns).
experiment:
  out: runs/experiment_ur5e
  jobs: 2
  steps: 100000
  # Seed-major order: every finished pair of runs is a comparison (a session may end first).
  runs:
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [0]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [0]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [1]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [1]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar, sac, ft], seeds: [2]}
  - {task: wipe, config: [config/sac.yaml, config/transfer_wipe_ur5e_cpu.yaml],
     source: src/qavatar_bringup/sources/wipe_panda, methods: [qavatar, sac, ft], seeds: [2]}
  - {task: door, launch: config/launch/transfer_door_ur5e.launch.yaml, name: graph,
     methods: [qavatar], seeds: [0]}
  - {task: door, config: [config/sac.yaml, config/transfer_door_ur5e.yaml], name: paper,
     source: src/qavatar_bringup/sources/door_panda, methods: [qavatar], seeds: [0]}
