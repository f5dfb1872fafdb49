task: wipe
robot: ur5e
steps: 100000
eval_episodes: 5
eval_mean_return: 177.3187207
eval_std_return: 71.47168936
eval_success_rate: 0.4
