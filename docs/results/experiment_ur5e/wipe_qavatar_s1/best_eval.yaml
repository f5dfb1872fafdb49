task: wipe
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 151.6571499
eval_std_return: 35.44950332
eval_success_rate: 0
