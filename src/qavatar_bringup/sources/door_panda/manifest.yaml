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
model_at_steps: 350000    # the training step of the shipped checkpoint
steps_trained: 500000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_v3_s0"
train_seed: 0
train_commit: d06ae5f   # the build that trained it
ship_commit: 6a74402
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/door_panda/sac.ckpt --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 193.1849
  std_return: 124.2485
  success_rate: 0.0000
  in_training_eval_of_best: "245.5407521 over 5 episodes"
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 181.533
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 46
      epochs: 49
      best_epoch: 19
      val_nll: 8386.79
      recall: 0.990667
      accuracy: 0
      fit_seconds: 50.7605
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 8
      epochs: 46
      best_epoch: 16
      val_nll: 1.33142
      recall: 0.999
      accuracy: 0.7871
      fit_seconds: 29.7534
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 181.533
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 46
      epochs: 37
      best_epoch: 7
      val_nll: 3033.63
      recall: 0.997
      accuracy: 0
      fit_seconds: 836.461
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 8
      epochs: 41
      best_epoch: 11
      val_nll: 3.4634
      recall: 0.998667
      accuracy: 0.6012
      fit_seconds: 157.241
      skipped_steps: 0
  paper_authors:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 60
    rollout_mean_return: 181.533
    schedule: authors
    learning_rate: 1e-05
    batch_size: 512
    seed: 0
    state:
      file: flow_paper_authors_state.ckpt
      dim: 46
      epochs: 5000
      epochs_planned: 5000
      finished: true
      best_epoch: 14
      val_nll: 78104.2
      recall: 0.980333
      accuracy: 0
      fit_seconds: 50256.1
      skipped_steps: 0
    action:
      file: flow_paper_authors_action.ckpt
      dim: 8
      epochs: 5000
      epochs_planned: 5000
      finished: true
      best_epoch: 4
      val_nll: 18358.9
      recall: 0.959
      accuracy: 0.5835
      fit_seconds: 41545.4
      skipped_steps: 0
