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

flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 38.6253
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 46
      epochs: 57
      best_epoch: 27
      val_nll: 78.2654
      recall: 0.993667
      accuracy: 0
      fit_seconds: 74.6739
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 8
      epochs: 39
      best_epoch: 9
      val_nll: 6.37459
      recall: 0.998333
      accuracy: 0.8294
      fit_seconds: 29.8333
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 38.6253
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 46
      epochs: 31
      best_epoch: 1
      val_nll: 40.297
      recall: 0.999
      accuracy: 0
      fit_seconds: 324.755
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 8
      epochs: 65
      best_epoch: 35
      val_nll: 8.08614
      recall: 0.997333
      accuracy: 0.7528
      fit_seconds: 512.743
      skipped_steps: 0
