task: wipe
robot: ur5e
steps: 94000
eval_episodes: 5
eval_mean_return: 131.7147633
eval_std_return: 15.30854159
eval_success_rate: 0
