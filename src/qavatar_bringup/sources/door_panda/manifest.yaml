# Panda source model for the door transfer (written by scripts/ship-source).
task: door
robot: panda
algorithm: sac
obs_dim: 46
act_dim: 8
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
best_at_steps: 222000     # the checkpoint with the best in-training evaluation
steps_trained: 228000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config src/qavatar_bringup/config/train_door_panda.yaml --seed 0 --out runs/source_door_panda_s0"
train_seed: 0
train_commit: 80c3a74   # the build that trained it
ship_commit: 347f82e
evaluation:
  command: "qavatar eval --policy runs/source_door_panda_s0/best --task door --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 568.0392
  std_return: 406.8591
  success_rate: 0.7500
  in_training_eval: "669.4835064 over 5 episodes"
