task: wipe
robot: ur5e
steps: 96000
eval_episodes: 5
eval_mean_return: 133.0289156
eval_std_return: 14.4606611
eval_success_rate: 0
