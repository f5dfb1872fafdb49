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
model_at_steps: 262000    # the training step of the shipped checkpoint
steps_trained: 338000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_wipe_panda.yaml --seed 0 --out runs/source_wipe_panda_s0 --resume"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: a3361c3
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/wipe_panda/sac.ckpt --task wipe --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 128.8644
  std_return: 66.5037
  success_rate: 0.1000
  in_training_eval_of_best: "190.2814359 over 5 episodes"
flows:
  cpu:
    kind: separate
    couplings: 6
    hidden: 64
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 71
    rollout_mean_return: 148.708
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_cpu_state.ckpt
      dim: 37
      epochs: 33
      best_epoch: 3
      val_nll: 691.782
      recall: 0.998333
      accuracy: 0
      fit_seconds: 32.8127
      skipped_steps: 0
    action:
      file: flow_cpu_action.ckpt
      dim: 7
      epochs: 37
      best_epoch: 7
      val_nll: 2.53305
      recall: 0.998667
      accuracy: 0.8889
      fit_seconds: 38.1533
      skipped_steps: 0
  paper:
    kind: separate
    couplings: 6
    hidden: 256
    fit_dtype: float32
    samples: 60000
    rollout_episodes: 71
    rollout_mean_return: 148.708
    learning_rate: 0.0001
    batch_size: 512
    patience: 30
    seed: 0
    state:
      file: flow_paper_state.ckpt
      dim: 37
      epochs: 35
      best_epoch: 5
      val_nll: 304.514
      recall: 0.997
      accuracy: 0
      fit_seconds: 369.154
      skipped_steps: 0
    action:
      file: flow_paper_action.ckpt
      dim: 7
      epochs: 41
      best_epoch: 11
      val_nll: 2.80947
      recall: 0.998667
      accuracy: 0.695
      fit_seconds: 362.763
      skipped_steps: 0
