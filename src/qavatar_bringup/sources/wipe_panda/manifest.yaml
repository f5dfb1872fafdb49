# Panda source model for the wipe transfer (written by scripts/ship-source).
task: wipe
robot: panda
task_version: 3   # the task version it was trained on (EnvSpec::task_version)
algorithm: sac
obs_dim: 37
act_dim: 7
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
model_at_steps: 424000    # the training step of the shipped checkpoint
steps_trained: 500000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_wipe_panda.yaml --seed 0 --out runs/source_wipe_panda_v3_s0"
train_seed: 0
train_commit: d06ae5f   # the build that trained it
ship_commit: 0f196bf
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/wipe_panda/sac.ckpt --task wipe --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 118.3758
  std_return: 32.8060
  success_rate: 0.0000
  in_training_eval_of_best: "146.3521324 over 5 episodes"
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 252
    rollout_mean_return: 113.019
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 37
      epochs: 172
      best_epoch: 142
      val_nll: -2.00706
      recall: 0.997
      accuracy: 0
      fit_seconds: 181.174
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 7
      epochs: 43
      best_epoch: 13
      val_nll: 1.28133
      recall: 0.999333
      accuracy: 0.8642
      fit_seconds: 21.0628
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 252
    rollout_mean_return: 113.019
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 37
      epochs: 93
      best_epoch: 63
      val_nll: -2.30772
      recall: 0.999
      accuracy: 0
      fit_seconds: 446.193
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 7
      epochs: 50
      best_epoch: 20
      val_nll: 2.29938
      recall: 0.998
      accuracy: 0.6667
      fit_seconds: 232.954
      skipped_steps: 0
