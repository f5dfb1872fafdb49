# Panda source model for the wipe transfer (written by scripts/ship-source).
task: wipe
robot: panda
task_version: 2   # the task version it was trained on (EnvSpec::task_version)
algorithm: sac
obs_dim: 37
act_dim: 7
hidden_sizes: [256, 256]
gamma: 0.9
checkpoint: sac.ckpt
model_at_steps: 262000    # the training step of the shipped checkpoint
steps_trained: 338000            # the run's length when it was shipped (paper: 500000)
train_command: "qavatar train --config config/train_wipe_panda.yaml --seed 0 --out runs/source_wipe_panda_s0 --resume"
train_seed: 0
train_commit: 57362d8   # the build that trained it
ship_commit: a3361c3
evaluation:
  command: "qavatar eval --policy src/qavatar_bringup/sources/wipe_panda/sac.ckpt --task wipe --robot panda --episodes 20 --seed 0 --json"
  episodes: 20
  deterministic: true
  mean_return: 128.8644
  std_return: 66.5037
  success_rate: 0.1000
  in_training_eval_of_best: "190.2814359 over 5 episodes"
