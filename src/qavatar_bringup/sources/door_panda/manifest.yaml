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
model_at_steps: 398000    # the training step of the shipped checkpoint
steps_trained: 500000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_s0 --resume"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: 0c408ee
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/door_panda/sac.ckpt --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 922.3628
  std_return: 159.0331
  success_rate: 0.9500
  in_training_eval_of_best: "966.0725085 over 5 episodes"
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 792.624
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 46
      epochs: 37
      best_epoch: 7
      val_nll: 66.371
      recall: 0.997
      accuracy: 0
      fit_seconds: 51.4928
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 8
      epochs: 45
      best_epoch: 15
      val_nll: 1.23208
      recall: 0.999667
      accuracy: 0.7879
      fit_seconds: 39.8734
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 792.624
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 46
      epochs: 44
      best_epoch: 14
      val_nll: 67.1058
      recall: 0.996667
      accuracy: 0
      fit_seconds: 399.052
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 8
      epochs: 35
      best_epoch: 5
      val_nll: 2.28185
      recall: 0.999
      accuracy: 0.5764
      fit_seconds: 259.593
      skipped_steps: 0
