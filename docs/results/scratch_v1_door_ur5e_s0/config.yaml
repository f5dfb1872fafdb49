# resolved parameters of this run (source after '#')
train:
  ros__parameters:
    env.horizon: 1000  # train_config.yaml
    env.horizon_is_terminal: false  # train_config.yaml
    env.initial_noise: 0.02  # default
    env.reward_scale: 1.0  # default
    env.reward_shaping: true  # train_config.yaml
    out: "runs/scratch_v1_door_ur5e_s0"  # -p
    resume: false  # default
    robot: "ur5e"  # train_config.yaml
    sac.batch_size: 256  # train_config.yaml
    sac.buffer_size: 1000000  # train_config.yaml
    sac.ent_coef_init: 1.0  # train_config.yaml
    sac.gradient_steps: 1  # default
    sac.hidden_sizes: [256, 256]  # train_config.yaml
    sac.learn_ent_coef: true  # default
    sac.learning_rate: 0.00029999999999999997  # train_config.yaml
    sac.learning_starts: 100  # train_config.yaml
    sac.tau: 0.0050000000000000001  # train_config.yaml
    sac.train_freq: 1  # default
    sac.truncation_is_terminal: false  # default
    seed: 0  # -p
    task: "door"  # train_config.yaml
    threads: 1  # default
    train.checkpoint_interval: 20000  # train_config.yaml
    train.checkpoint_replay_buffer: true  # train_config.yaml
    train.eval_episodes: 5  # train_config.yaml
    train.eval_interval: 2000  # train_config.yaml
    train.keep_checkpoints: 2  # default
    train.log_interval: 2000  # train_config.yaml
    train.total_steps: 50000  # -p
