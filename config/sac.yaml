# SAC's settings for every training process, as the paper ran them (Stable-Baselines3 1.7's
# defaults, which are also the code's): the one place to change them. The task configs layer
# on it (a later file wins, so a task config may still override a key):
#   qavatar train --config config/sac.yaml --config config/train_door_ur5e.yaml
#   qavatar transfer --config config/sac.yaml --config config/transfer_door_ur5e_cpu.yaml ...
# The launch files load it for the learner before the graph file, and the experiments list it
# before their configs. One section per program that trains (YAML anchors: the same block).
train: &sac
  ros__parameters:
    sac:
      learning_rate: 0.0003
      batch_size: 256
      buffer_size: 1000000
      learning_starts: 100
      tau: 0.005
      hidden_sizes: [256, 256]
      ent_coef_init: 1.0
transfer: *sac
learner_node: *sac
