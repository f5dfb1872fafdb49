# SAC from scratch on Door with the UR5e: the target task's difficulty, which the transfer
# experiments are read against (the paper's budget for the arm tasks is 100k target steps).
#   qavatar train --config config/sac.yaml --config <this file> [--steps N] [--seed S] [--out DIR] [--resume]
train:
  ros__parameters:
    task: door
    robot: ur5e
    seed: 0
    env:
      horizon: 1000
      horizon_is_terminal: true    # as the paper's code stored the horizon step (task version 3)
      reward_shaping: true
    train:
      total_steps: 100000
      eval_interval: 2000
      eval_episodes: 5
      log_interval: 2000
      checkpoint_interval: 20000
      checkpoint_replay_buffer: true
