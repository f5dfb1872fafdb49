task: wipe
robot: ur5e
steps: 64000
eval_episodes: 5
eval_mean_return: 110.250349
eval_std_return: 6.954326514
eval_success_rate: 0
