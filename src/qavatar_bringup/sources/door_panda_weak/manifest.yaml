# Panda source model for the door transfer (written by scripts/ship-source).
task: door
robot: panda
task_version: 2   # the task version it was trained on (EnvSpec::task_version)
algorithm: sac
obs_dim: 46
act_dim: 8
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
model_at_steps: 20000    # the training step of the shipped checkpoint
steps_trained: 86000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_s0"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: 60fe157
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/door_panda_weak/sac.ckpt --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 48.3098
  std_return: 51.0674
  success_rate: 0.0000

