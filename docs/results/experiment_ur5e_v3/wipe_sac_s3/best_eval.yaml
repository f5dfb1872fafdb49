task: wipe
robot: ur5e
steps: 72000
eval_episodes: 5
eval_mean_return: 117.0426203
eval_std_return: 49.24118458
eval_success_rate: 0.2
