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
model_at_steps: 254000    # the training step of the shipped checkpoint
steps_trained: 332000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_s0 --resume"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: a3361c3
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/door_panda/sac.ckpt --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 845.7336
  std_return: 236.1053
  success_rate: 0.9500
  in_training_eval_of_best: "945.0266871 over 5 episodes"
