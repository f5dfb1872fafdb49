# resolved parameters of this run (source after '#')
learner_node:
  ros__parameters:
    learner.act_dim: 7  # /work/main/config/launch/../graph_door_ur5e.yaml
    learner.credit_window: 8  # /work/main/config/launch/../graph_door_ur5e.yaml
    learner.eval_namespace: "ur5e_eval"  # /work/main/config/launch/../graph_door_ur5e.yaml
    learner.eval_timeout_s: 600  # default
    learner.max_backlog: 10000  # default
    learner.namespaces: [ur5e]  # /work/main/config/launch/../graph_door_ur5e.yaml
    learner.obs_dim: 51  # /work/main/config/launch/../graph_door_ur5e.yaml
    learner.publish_every: 1  # /work/main/config/launch/../graph_door_ur5e.yaml
    out: "runs/quickstart_graph_v3"  # -p
    qavatar.alpha_chunk: 4096  # default
    qavatar.alpha_interval: 1000  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.alpha_samples: 20000  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.fixed_alpha: 0.5  # default
    qavatar.flow_profile: "cpu"  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_batch_size: 256  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_learning_rate: 0.0001  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.mapping_weight_decay: 0.01  # /work/main/config/launch/../graph_door_ur5e.yaml
    qavatar.method: "qavatar"  # -p
    qos_profiles_file: ""  # default
    resume: false  # -p
    resume_if_present: true  # -p
    robot: "ur5e"  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.batch_size: 256  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.buffer_size: 1000000  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.ent_coef_init: 1  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.gradient_steps: 1  # default
    sac.hidden_sizes: [256, 256]  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.learn_ent_coef: true  # default
    sac.learning_rate: 0.00029999999999999997  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.learning_starts: 100  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.tanh_log_prob: "sb3"  # default
    sac.tau: 0.0050000000000000001  # /work/main/config/launch/../graph_door_ur5e.yaml
    sac.train_freq: 1  # default
    sac.truncation_is_terminal: false  # default
    seed: 0  # -p
    source: "/work/main/config/launch/../../src/qavatar_bringup/sources/door_panda"  # -p
    task: "door"  # /work/main/config/launch/../graph_door_ur5e.yaml
    threads: 1  # default
    train.checkpoint_interval: 2000  # /work/main/config/launch/../graph_door_ur5e.yaml
    train.checkpoint_replay_buffer: true  # /work/main/config/launch/../graph_door_ur5e.yaml
    train.eval_episodes: 5  # /work/main/config/launch/../graph_door_ur5e.yaml
    train.eval_interval: 2000  # /work/main/config/launch/../graph_door_ur5e.yaml
    train.keep_checkpoints: 2  # default
    train.log_interval: 2000  # /work/main/config/launch/../graph_door_ur5e.yaml
    train.total_steps: 10000  # -p
