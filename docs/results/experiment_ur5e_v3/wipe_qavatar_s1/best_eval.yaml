task: wipe
robot: ur5e
steps: 88000
eval_episodes: 5
eval_mean_return: 114.9669177
eval_std_return: 24.02177358
eval_success_rate: 0
