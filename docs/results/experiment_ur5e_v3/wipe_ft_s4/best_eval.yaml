task: wipe
robot: ur5e
steps: 94000
eval_episodes: 5
eval_mean_return: 123.2880196
eval_std_return: 24.51187428
eval_success_rate: 0
