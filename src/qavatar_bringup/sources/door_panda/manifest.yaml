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
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 651.986
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 46
      epochs: 38
      best_epoch: 8
      val_nll: 104.122
      recall: 0.995667
      accuracy: 0
      fit_seconds: 225.286
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 8
      epochs: 89
      best_epoch: 59
      val_nll: 1.79389
      recall: 0.998667
      accuracy: 0.8761
      fit_seconds: 162.436
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 651.986
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 46
      epochs: 36
      best_epoch: 6
      val_nll: 87.5762
      recall: 0.995
      accuracy: 0
      fit_seconds: 605.36
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 8
      epochs: 68
      best_epoch: 38
      val_nll: 1.57423
      recall: 0.999
      accuracy: 0.7456
      fit_seconds: 463.367
      skipped_steps: 0
