# SAC from scratch on door/UR5e with the task-version-1 build (commit 6fba71a), for the old-vs-new
# difficulty comparison of issue 7; otherwise identical to config/train_door_ur5e.yaml.
#   qavatar train --config <this file> [--steps N] [--seed S] [--out DIR] [--resume]
train:
  ros__parameters:
    task: door
    robot: ur5e
    seed: 0
    env:
      horizon: 1000
      horizon_is_terminal: false
      reward_shaping: true
    sac:
      learning_rate: 0.0003
      batch_size: 256
      buffer_size: 1000000
      learning_starts: 100
      tau: 0.005
      hidden_sizes: [256, 256]
      ent_coef_init: 1.0
    train:
      total_steps: 50000
      eval_interval: 2000
      eval_episodes: 5
      log_interval: 2000
      checkpoint_interval: 20000
      checkpoint_replay_buffer: true
