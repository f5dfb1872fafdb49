# Panda source model for the door transfer (written by scripts/ship-source).
task: door
robot: panda
task_version: 3   # the task version it was trained on (EnvSpec::task_version)
algorithm: sac
obs_dim: 46
act_dim: 8
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
model_at_steps: 100000    # the training step of the shipped checkpoint
steps_trained: 500000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_v3_s0"
train_seed: 0
train_commit: d06ae5f   # the build that trained it
ship_commit: 6a74402
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/door_panda_weak/sac.ckpt --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 34.8747
  std_return: 29.1897
  success_rate: 0.0000

flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 28.5891
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 46
      epochs: 40
      best_epoch: 10
      val_nll: 690.603
      recall: 0.996667
      accuracy: 0
      fit_seconds: 45.4949
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 8
      epochs: 49
      best_epoch: 19
      val_nll: 1.59551
      recall: 0.998667
      accuracy: 0.8066
      fit_seconds: 30.4207
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 28.5891
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 46
      epochs: 89
      best_epoch: 59
      val_nll: 75.5061
      recall: 0.995333
      accuracy: 0
      fit_seconds: 607.847
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 8
      epochs: 31
      best_epoch: 1
      val_nll: 4.05257
      recall: 0.998667
      accuracy: 0.5068
      fit_seconds: 251.039
      skipped_steps: 0
