# resolved parameters of this run (source after '#')
learner_node:
  ros__parameters:
    learner.credit_window: 8  # config/launch/../graph_door_ur5e.yaml
    learner.eval_namespace: "ur5e_eval"  # config/launch/../graph_door_ur5e.yaml
    learner.max_backlog: 10000  # default
    learner.namespaces: [ur5e]  # config/launch/../graph_door_ur5e.yaml
    learner.publish_every: 1  # config/launch/../graph_door_ur5e.yaml
    out: "runs/experiment_ur5e/door_qavatar_graph_s0"  # -p
    qavatar.alpha_chunk: 4096  # default
    qavatar.alpha_interval: 1000  # config/launch/../graph_door_ur5e.yaml
    qavatar.alpha_samples: 20000  # config/launch/../graph_door_ur5e.yaml
    qavatar.fixed_alpha: 0.5  # default
    qavatar.flow_profile: "cpu"  # config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_batch_size: 256  # config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_learning_rate: 0.0001  # config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_weight_decay: 0.01  # config/launch/../graph_door_ur5e.yaml
    qavatar.method: "qavatar"  # -p
    qos_profiles_file: ""  # default
    resume: false  # -p
    robot: "ur5e"  # config/launch/../graph_door_ur5e.yaml
    sac.batch_size: 256  # config/launch/../graph_door_ur5e.yaml
    sac.buffer_size: 1000000  # config/launch/../graph_door_ur5e.yaml
    sac.ent_coef_init: 1  # config/launch/../graph_door_ur5e.yaml
    sac.gradient_steps: 1  # default
    sac.hidden_sizes: [256, 256]  # config/launch/../graph_door_ur5e.yaml
    sac.learn_ent_coef: true  # default
    sac.learning_rate: 0.00029999999999999997  # config/launch/../graph_door_ur5e.yaml
    sac.learning_starts: 100  # config/launch/../graph_door_ur5e.yaml
    sac.tanh_log_prob: "sb3"  # default
    sac.tau: 0.0050000000000000001  # config/launch/../graph_door_ur5e.yaml
    sac.train_freq: 1  # default
    sac.truncation_is_terminal: false  # default
    seed: 0  # -p
    source: "config/launch/../../src/qavatar_bringup/sources/door_panda"  # -p
    task: "door"  # config/launch/../graph_door_ur5e.yaml
    threads: 1  # default
    train.checkpoint_interval: 20000  # config/launch/../graph_door_ur5e.yaml
    train.checkpoint_replay_buffer: true  # config/launch/../graph_door_ur5e.yaml
    train.eval_episodes: 5  # config/launch/../graph_door_ur5e.yaml
    train.eval_interval: 2000  # config/launch/../graph_door_ur5e.yaml
    train.keep_checkpoints: 2  # default
    train.log_interval: 2000  # config/launch/../graph_door_ur5e.yaml
    train.total_steps: 100000  # -p
