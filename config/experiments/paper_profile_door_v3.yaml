# The flows' effect on task version 3 (issue 21): QAvatar with the paper profile (256-wide flow
# nets, α from 1e5 samples) on Door/UR5e, with the authors'-schedule flows (seeds 0-2) and with
# the early-stopped ones (seed 0), 100 000 steps, the grid's evaluation and snapshots. Beside the
# main grid's `cpu`-profile seeds (config/experiments/ur5e_v3.yaml), so the schedule's effect is
# seen apart from the profile's. About 10-12 steps/s per run with two side by side: 2.5 h each.
#   qavatar experiment --config config/experiments/paper_profile_door_v3.yaml [--only ...]
#   qavatar report runs/experiment_ur5e_v3/door_qavatar_s* runs/experiment_paper_door_v3/* \
#       --split-by qavatar.flow_profile --baselines docs/results/baselines_task_v3.jsonl --out DIR
experiment:
  out: runs/experiment_paper_door_v3
  jobs: 2
  steps: 100000
  runs:
  - {task: door, name: authors, methods: [qavatar], seeds: [0, 1, 2],
     config: [config/sac.yaml, config/transfer_door_ur5e.yaml, config/experiments/snapshots_every_10k.yaml,
              config/experiments/flows_paper_authors.yaml],
     source: src/qavatar_bringup/sources/door_panda}
  - {task: door, name: early_stop, methods: [qavatar], seeds: [0],
     config: [config/sac.yaml, config/transfer_door_ur5e.yaml, config/experiments/snapshots_every_10k.yaml],
     source: src/qavatar_bringup/sources/door_panda}
