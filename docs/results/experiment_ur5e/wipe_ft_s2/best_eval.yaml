task: wipe
robot: ur5e
steps: 92000
eval_episodes: 5
eval_mean_return: 99.68052262
eval_std_return: 31.74488417
eval_success_rate: 0
