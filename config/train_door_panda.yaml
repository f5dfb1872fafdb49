# SAC on Door with the Panda: the source model of the Door transfer (paper: 500k steps,
# SB3 defaults, gamma 0.9, best checkpoint by evaluation every 2000 steps over 5 episodes).
#   qavatar train --config config/sac.yaml --config <this file> [--steps N] [--seed S] [--out DIR] [--resume]
train:
  ros__parameters:
    task: door
    robot: panda
    seed: 0
    env:
      horizon: 1000
      horizon_is_terminal: true    # robosuite v1.3 ends the episode with done at the horizon; the paper's code stored it as terminal
      reward_shaping: true
    train:
      total_steps: 500000
      eval_interval: 2000
      eval_episodes: 5
      log_interval: 2000
      checkpoint_interval: 20000
      checkpoint_replay_buffer: true
