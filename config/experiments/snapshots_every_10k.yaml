# Layered after a transfer config in the task-version-3 grid: the agent is kept every 10 000
# steps (snapshots/step_<N>/sac.ckpt, no replay buffer) so that scripts/evaluate-snapshots can
# evaluate each over 20 deterministic episodes beside the in-training 5 (issue 21).
transfer:
  ros__parameters:
    train:
      snapshot_interval: 10000
