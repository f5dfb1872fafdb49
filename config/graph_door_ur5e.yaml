# The node graph for Door/UR5e (config/launch/transfer_door_ur5e.launch.yaml): one ROS 2
# parameters file, a section per node. The learner's settings are those of
# config/transfer_door_ur5e_cpu.yaml (QAvatar, cpu-profile flows); the sim's task settings
# are its env: block. SAC's settings: config/sac.yaml, loaded before this file.
sim_node:
  ros__parameters:
    task: door
    robot: ur5e
    mode: lockstep
    learner_protocol: true
    horizon: 1000
    horizon_is_terminal: true    # as the paper's code stored the horizon step (task version 3)
    reward_shaping: true
policy_node:
  ros__parameters:
    mode: training
learner_node:
  ros__parameters:
    task: door
    robot: ur5e
    seed: 0
    learner:
      namespaces: [ur5e]
      eval_namespace: ur5e_eval
      obs_dim: 51      # the sizes a sim must announce to be admitted (docs/node_graph.md)
      act_dim: 7
      credit_window: 8
      publish_every: 1
    qavatar:
      method: qavatar
      alpha_interval: 1000
      alpha_samples: 20000
      mapping_batch_size: 256
      mapping_learning_rate: 0.0001
      mapping_weight_decay: 0.01
      flow_profile: cpu
    train:
      total_steps: 100000
      eval_interval: 2000
      eval_episodes: 5
      log_interval: 2000
      checkpoint_interval: 2000      # a resumed learner redoes at most 2000 steps (about 3 min of QAvatar here)
      checkpoint_replay_buffer: true
