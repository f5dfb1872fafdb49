# Panda source model for the wipe transfer (written by scripts/ship-source).
task: wipe
robot: panda
task_version: 2   # the task version it was trained on (EnvSpec::task_version)
algorithm: sac
obs_dim: 37
act_dim: 7
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
model_at_steps: 498000    # the training step of the shipped checkpoint
steps_trained: 500000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_wipe_panda.yaml --seed 0 --out runs/source_wipe_panda_s0 --resume"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: 0c408ee
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/wipe_panda/sac.ckpt --task wipe --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 165.5910
  std_return: 114.7432
  success_rate: 0.0000
  in_training_eval_of_best: "244.6347309 over 5 episodes"
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 75
    rollout_mean_return: 171.602
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 37
      epochs: 46
      best_epoch: 16
      val_nll: 91.9308
      recall: 0.996333
      accuracy: 0
      fit_seconds: 54.929
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 7
      epochs: 31
      best_epoch: 1
      val_nll: 24.0828
      recall: 0.997333
      accuracy: 0.5224
      fit_seconds: 27.7225
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 75
    rollout_mean_return: 171.602
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 37
      epochs: 73
      best_epoch: 43
      val_nll: 123.531
      recall: 0.997667
      accuracy: 0
      fit_seconds: 550.409
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 7
      epochs: 36
      best_epoch: 6
      val_nll: 6.72039
      recall: 0.997667
      accuracy: 0.6692
      fit_seconds: 183.558
      skipped_steps: 0
