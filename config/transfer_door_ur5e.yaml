# Door: the UR5e learns with the frozen Panda source (QAvatar by default); the paper's profile: 6 couplings of 256-wide flow nets, alpha from up to 1e5 replay samples.
#   qavatar transfer --config config/sac.yaml --config <this file> --source src/qavatar_bringup/sources/door_panda \
#       [--method sac|qavatar|dqt|fixed_alpha|identity_mapping|ft] [--steps N] [--seed S] [--out DIR] [--resume]
# The source directory needs flows of this profile: qavatar fit-flow --source DIR --profile paper
transfer:
  ros__parameters:
    task: door
    robot: ur5e
    seed: 0
    env:
      horizon: 1000
      horizon_is_terminal: true    # as the paper's code stored the horizon step (task version 3)
      reward_shaping: true
    qavatar:
      method: qavatar
      alpha_interval: 1000
      alpha_samples: 100000
      mapping_batch_size: 256
      mapping_learning_rate: 0.0001
      mapping_weight_decay: 0.01
      flow_profile: paper
    train:
      total_steps: 100000
      eval_interval: 2000
      eval_episodes: 5
      log_interval: 2000
      checkpoint_interval: 20000
      checkpoint_replay_buffer: true
