task: wipe
robot: ur5e
steps: 80000
eval_episodes: 5
eval_mean_return: 136.0604355
eval_std_return: 9.13455995
eval_success_rate: 0
