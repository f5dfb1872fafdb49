task: wipe
robot: ur5e
steps: 70000
eval_episodes: 5
eval_mean_return: 112.8357138
eval_std_return: 40.18509347
eval_success_rate: 0
