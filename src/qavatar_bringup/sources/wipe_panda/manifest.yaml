# Panda source model for the wipe transfer (written by scripts/ship-source).
task: wipe
robot: panda
algorithm: sac
obs_dim: 37
act_dim: 7
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
best_at_steps: 234000     # the checkpoint with the best in-training evaluation
steps_trained: 242000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config src/qavatar_bringup/config/train_wipe_panda.yaml --seed 0 --out runs/source_wipe_panda_s0"
train_seed: 0
train_commit: 80c3a74   # the build that trained it
ship_commit: 347f82e
evaluation:
  command: "qavatar eval --policy runs/source_wipe_panda_s0/best --task wipe --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 104.0757
  std_return: 115.6774
  success_rate: 0.2500
  in_training_eval: "200.303776 over 5 episodes"
