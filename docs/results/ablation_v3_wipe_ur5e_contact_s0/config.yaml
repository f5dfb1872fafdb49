# resolved parameters of this run (source after '#')
train:
  ros__parameters:
    env.arm_controller: "robosuite"  # default
    env.contact_model: "v2"  # -p
    env.door_model: "robosuite"  # default
    env.gripper_model: "robosuite"  # default
    env.horizon: 1000  # config/train_wipe_ur5e.yaml
    env.horizon_is_terminal: true  # config/train_wipe_ur5e.yaml
    env.initial_noise: 0.02  # default
    env.models_dir: ""  # default
    env.reward_scale: 1  # default
    env.reward_shaping: true  # config/train_wipe_ur5e.yaml
    out: "runs/ablation_v3_wipe_ur5e_contact_s0"  # -p
    resume: false  # default
    robot: "ur5e"  # config/train_wipe_ur5e.yaml
    sac.batch_size: 256  # config/train_wipe_ur5e.yaml
    sac.buffer_size: 1000000  # config/train_wipe_ur5e.yaml
    sac.ent_coef_init: 1  # config/train_wipe_ur5e.yaml
    sac.gradient_steps: 1  # default
    sac.hidden_sizes: [256, 256]  # config/train_wipe_ur5e.yaml
    sac.learn_ent_coef: true  # default
    sac.learning_rate: 0.00029999999999999997  # config/train_wipe_ur5e.yaml
    sac.learning_starts: 100  # config/train_wipe_ur5e.yaml
    sac.tanh_log_prob: "sb3"  # default
    sac.tau: 0.0050000000000000001  # config/train_wipe_ur5e.yaml
    sac.train_freq: 1  # default
    sac.truncation_is_terminal: false  # default
    seed: 0  # -p
    task: "wipe"  # config/train_wipe_ur5e.yaml
    threads: 1  # default
    train.checkpoint_interval: 20000  # config/train_wipe_ur5e.yaml
    train.checkpoint_replay_buffer: true  # config/train_wipe_ur5e.yaml
    train.eval_episodes: 5  # config/train_wipe_ur5e.yaml
    train.eval_interval: 2000  # config/train_wipe_ur5e.yaml
    train.keep_checkpoints: 2  # default
    train.log_interval: 2000  # config/train_wipe_ur5e.yaml
    train.total_steps: 100000  # -p
